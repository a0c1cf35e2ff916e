"""The finger looks' table as markdown (docs/morphology.md, "Fingers on the held-out seeds"): per
parameter set and frame, on each substrate, the fingers and spikes per sheet, the old count, the
fingers' L, W and N, the velocity correlation length and the sanity limit's fingers check, from a
finger look's results (results/<look>/fingers.csv and protrusions.csv, rule fingers_measure)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from ..claims.variant_scores import sanity

__all__ = ["SET_NAMES", "fingers_markdown"]

SUBSTRATES = ("9.4kPa", "21kPa", "33kPa")
#: a set's name in the documents (others as given)
SET_NAMES = {"table2": "Table 2", "calibrated": "calibrated", "parent": "parent",
             "extension": "calibrated + extension"}
#: um, issue 32's finger length (the fingers with at least this L are counted apart)
LONG = 50.0


def _per(values: Sequence[str]) -> str:
    return " / ".join(values)


def _num(v, fmt: str) -> str:
    return "-" if v is None or not np.isfinite(v) else format(v, fmt)


def fingers_markdown(sheets: pd.DataFrame, protrusions: pd.DataFrame,
                     limits: Mapping | None = None, sets: Sequence[str] | None = None) -> str:
    """One row per set and frame (sets in `sets` order, default their order in `sheets`): per
    substrate (9.4 / 21 / 33 kPa) fingers and spikes per sheet (mean +- sd over the sheets),
    the mean of the old `n_fingers`, the fingers' L, W and N medians (um, um, cells), how many of
    the fingers have L >= 50 um, the mean velocity correlation length (um), the mean area of the
    holes torn into the sheet (% of the area inside its border; '-' in a table without the
    column) and the fingers check
    of ``claims.variant_scores.sanity`` (>= min_fingers per sheet and mean L >= min_finger_length
    on every substrate; limits: config values over the defaults). The header names the sheets
    per substrate (seeds)."""
    sets = list(sets) if sets is not None else list(dict.fromkeys(sheets["fset"]))
    counts = sorted(set(int(v) for v in sheets.groupby(["fset", "substrate", "time"]).size()))
    lines = [f"Sheets per set, substrate and frame: {', '.join(map(str, counts))}.", "",
             "| set | t (h) | fingers / sheet | spikes / sheet | `n_fingers` (spikes >20 um) | "
             "L median (um) | W median (um) | N median | fingers with L >= 50 um | "
             "corr. length (um) | holes (% of area) | fingers check |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for fset in sets:
        for t in sorted(set(sheets.loc[sheets["fset"] == fset, "time"])):
            st = sheets[(sheets["fset"] == fset) & (sheets["time"] == t)]
            pr = protrusions[(protrusions["fset"] == fset) & (protrusions["time"] == t)]
            cells = {k: [] for k in ("f", "s", "n", "L", "W", "N", "long", "corr", "holes")}
            for sub in SUBSTRATES:
                g = st[st["substrate"] == sub]
                fg = pr[(pr["substrate"] == sub) & (pr["kind"] == "finger")]
                cells["f"].append(f"{g['finger_count'].mean():.2f} ± {g['finger_count'].std(ddof=1):.2f}")
                cells["s"].append(f"{g['spike_count'].mean():.2f} ± {g['spike_count'].std(ddof=1):.2f}")
                cells["n"].append(f"{g['n_fingers'].mean():.2f}")
                for key, col, fmt in (("L", "L", ".0f"), ("W", "W", ".0f"), ("N", "N", ".0f")):
                    cells[key].append(_num(float(fg[col].median()) if len(fg) else None, fmt))
                cells["long"].append(f"{int((fg['L'] >= LONG).sum())}/{len(fg)}")
                cells["corr"].append(_num(float(g["velocity_corr_length"].mean()), ".0f"))
                cells["holes"].append(_num(float(g["hole_pct"].mean()), ".1f")
                                      if "hole_pct" in g else "-")
            check = "passes" if sanity(st, limits)["sane_fingers"] else "fails"
            lines.append(f"| {SET_NAMES.get(fset, fset)} | {t:g} | " +
                         " | ".join(_per(cells[k]) for k in ("f", "s", "n", "L", "W", "N", "long", "corr",
                                                             "holes"))
                         + f" | {check} |")
    return "\n".join(lines)
