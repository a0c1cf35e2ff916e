"""Shared look, labels and the figure writer for every figure (the observables' titles and axis
labels: ``measure.metadata``).

Figures are built on :class:`matplotlib.figure.Figure` objects (never pyplot), so no global
backend or rcParams state is touched; rendering goes through Agg (PNG) and the PDF backend.
The colour convention follows the paper: model in black, experiment in red.
"""

from __future__ import annotations

import contextlib
import math
import os
from collections.abc import Iterable, Iterator

import matplotlib

matplotlib.use("Agg")  # headless; harmless if pyplot was never imported

import matplotlib.figure
import numpy as np
import pandas as pd

from ..core.io import atomic
from ..measure.metadata import METADATA

DPI = 200

MODEL_COLOR = "black"
EXP_COLOR = "#d62728"  # red: experimental values transcribed from the paper
SEEDED_COLOR = "#1f77b4"  # blue: cells present at seeding (birth_time == 0)
BORN_COLOR = "#2ca02c"  # green: cells born by division
LEADER_COLOR = "#e600e6"  # magenta: leader cells
FOCUS_COLOR = "#00d5ff"  # cyan: the cell whose sector neighbours are shown
NEIGHBOUR_COLOR = "#ff0000"  # red: its six sector neighbours
CLAIM_COLOR = "#7f0000"  # dark red: the paper's qualitative claims, as text
NOTE_COLOR = "0.35"

SUBSTRATE_ORDER = ("9.4kPa", "21kPa", "33kPa")

RC = {
    "font.size": 9,
    "axes.titlesize": 9,
    "axes.labelsize": 9,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "legend.fontsize": 8,
    "figure.titlesize": 11,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "pdf.fonttype": 42,  # editable text in the PDF
    "ps.fonttype": 42,
    "savefig.dpi": DPI,
    "figure.dpi": 100,
}

#: grouping column -> x-axis label with units
GROUP_LABELS = {
    "substrate": "substrate stiffness (kPa)",
    "Fmax": "$F_{max}$ (µm h$^{-2}$)",
    "Fcable": "$F_{cable}$ (µm h$^{-2}$)",
}


def measurement_labels(measurement: str) -> tuple[str, str]:
    """(title, y label with units) of a summary column (``measure.metadata``); a column without
    metadata gets a neutral label."""
    o = METADATA.get(measurement)
    return (measurement, f"{measurement} (units as measured)") if o is None else (o.title, o.axis)


def group_label(group: str) -> str:
    return GROUP_LABELS.get(group, f"{group} (level)")


@contextlib.contextmanager
def style() -> Iterator[None]:
    """Apply the figure style for the duration of a block (rcParams restored afterwards)."""
    with matplotlib.rc_context(RC):
        yield


def new_figure(figsize: tuple[float, float]) -> matplotlib.figure.Figure:
    """A pyplot-free figure with constrained layout."""
    return matplotlib.figure.Figure(figsize=figsize, layout="constrained")


def save_figure(fig: matplotlib.figure.Figure, out_png: str, out_pdf: str | None = None,
                dpi: int = DPI) -> list[str]:
    """Write the figure as PNG (at ``dpi``) and optionally PDF, both or neither
    (``leadercells.core.io.atomic``). Returns the paths."""
    paths = [os.fspath(out_png)] + ([os.fspath(out_pdf)] if out_pdf is not None else [])
    with atomic(*paths) as temps:
        for tmp, fmt in zip([temps] if len(paths) == 1 else temps, ("png", "pdf")):
            # no creation date in the PDF: the same figure gives the same bytes
            fig.savefig(tmp, format=fmt, dpi=dpi,
                        metadata={"CreationDate": None} if fmt == "pdf" else None)
    return paths


def read_table(table) -> pd.DataFrame:
    """A DataFrame as given, or read from a CSV path."""
    if isinstance(table, pd.DataFrame):
        return table.copy()
    return pd.read_csv(table)


def time_step_label(summary: pd.DataFrame) -> str:
    """The runs' time step as a figure says it ("dt 2.5 min"; "dt 1-2.5 min" if the runs differ),
    from a summary table's ``dt_min`` column; "" for a table without it (older summaries)."""
    if "dt_min" not in summary or not summary["dt_min"].notna().any():
        return ""
    values = sorted({f"{float(v):.3g}" for v in summary["dt_min"].dropna()}, key=float)
    return f"dt {values[0]} min" if len(values) == 1 else f"dt {values[0]}-{values[-1]} min"


def level_key(value) -> str:
    """Canonical string for a group level, so 1600, 1600.0 and "1600.0" all match."""
    if isinstance(value, (bool, np.bool_)):
        return str(value)
    try:
        f = float(value)
    except (TypeError, ValueError):
        return str(value).strip()
    if math.isfinite(f):
        return f"{f:g}"
    return str(value).strip()


def order_levels(values: Iterable, group: str) -> list[str]:
    """Level keys in display order: the paper's substrate order, else numeric, else text order."""
    keys = list(dict.fromkeys(level_key(v) for v in values if not _is_missing(v)))
    if group == "substrate":
        known = [s for s in SUBSTRATE_ORDER if s in keys]
        return known + sorted(k for k in keys if k not in known)
    try:
        return sorted(keys, key=float)
    except ValueError:
        return sorted(keys)


def level_tick(key: str, group: str) -> str:
    """Tick text of a level key (``level_key``): '9.4kPa' -> '9.4 kPa'. A level's own text (file
    names, run names) is ``leadercells.config.levels.format_level``."""
    if group == "substrate" and key.endswith("kPa"):
        return key[:-3] + " kPa"
    return key


def _is_missing(v) -> bool:
    try:
        return bool(pd.isna(v))
    except (TypeError, ValueError):
        return False


def format_p(p: float) -> str:
    if p is None or not np.isfinite(p):
        return "p = n/a"
    if p < 1e-4:
        return "p < 0.0001"
    if p < 0.001:
        return f"p = {p:.4f}"
    return f"p = {p:.3f}"


def stars(p: float) -> str:
    if p is None or not np.isfinite(p):
        return "n/a"
    if p < 0.001:
        return "***"
    if p < 0.01:
        return "**"
    if p < 0.05:
        return "*"
    return "n.s."


def panel_label(ax, label: str) -> None:
    """Bold panel letter at the top-left, outside the axes."""
    ax.text(-0.02, 1.02, label, transform=ax.transAxes, ha="right", va="bottom",
            fontsize=12, fontweight="bold")
