"""Fig. 5: leader trajectories and their tortuosity per substrate (paper Fig. 5).

(a-c) The trajectory of every leader of one run per substrate (the experiment's first seed) over
      the whole run: border-origin leaders black before their onset and green after,
      interior-origin leaders blue before and red after; the border at the start and at the end
      in grey; a 100 um scale bar.
(d)   The tortuosity (path length over net displacement over the leader's own alive span) of
      every leader of every run, per substrate: box and points, n leaders and runs, the share of
      border-origin leaders.

Inputs: the leader-onset table (``results/events/leader_onsets.csv``: one row per onset, columns
run, substrate, seed, cell, onset_time (h), origin ("border" | "interior"), tortuosity, ...) and
the run files of the ``substrates`` experiment (docs/netcdf.md).
"""

from __future__ import annotations

import textwrap

import numpy as np
import pandas as pd
import xarray as xr
from matplotlib.lines import Line2D

from ..measure import observables
from . import eventmaps, style

ONSET_COLUMNS = ("run", "substrate", "seed", "cell", "onset_time", "origin", "tortuosity")
#: origin -> (colour before onset, colour after onset)
COLOURS = {"border": ("black", style.BORN_COLOR), "interior": (style.SEEDED_COLOR, style.EXP_COLOR)}
SCALE_BAR = 100.0  # um

CLAIM = ("Paper (claim 7): leader trajectories are straighter (tortuosity nearer 1) on 9.4 and "
         "33 kPa than on 21 kPa; most leaders were border cells.")


def read_onsets(onsets_csv) -> pd.DataFrame:
    """The onset table (path or DataFrame), checked for the columns this figure reads."""
    df = style.read_table(onsets_csv)
    missing = [c for c in ONSET_COLUMNS if c not in df.columns]
    if missing:
        raise ValueError(f"leader-onset table lacks column(s) {missing}; got {list(df.columns)}")
    bad = sorted(set(df["origin"].astype(str)) - set(COLOURS))
    if bad:
        raise ValueError(f"leader-onset table: origin must be 'border' or 'interior', got {bad}")
    df["substrate"] = df["substrate"].astype(str)
    return df


def leaders(onsets: pd.DataFrame) -> pd.DataFrame:
    """One row per leader (run, cell): its first onset (a cell can lead more than once)."""
    return (onsets.sort_values("onset_time").drop_duplicates(["run", "cell"], keep="first")
            .reset_index(drop=True))


def _first_runs(runs) -> dict[str, xr.Dataset | str]:
    """{substrate: the run of its lowest seed} from run paths or Datasets (paths read lazily)."""
    best: dict[str, tuple[int, object]] = {}
    for r in runs:
        if isinstance(r, xr.Dataset):
            attrs = r.attrs
        else:
            with xr.open_dataset(r) as ds:
                attrs = dict(ds.attrs)
        sub, seed = str(attrs.get("substrate", "unknown")), int(attrs.get("seed", 0))
        if sub not in best or seed < best[sub][0]:
            best[sub] = (seed, r)
    return {s: r for s, (_, r) in best.items()}


def _open(run) -> xr.Dataset:
    return run if isinstance(run, xr.Dataset) else xr.load_dataset(run)


def _outline(ax, ds: xr.Dataset, t: float, **kw) -> None:
    snap = observables.frame(ds, t)
    loop = observables.border_polygon(snap["xy"], snap["border_rank"])
    if len(loop):
        loop = np.vstack([loop, loop[:1]])
        ax.plot(loop[:, 0], loop[:, 1], **kw)


def trajectory_panel(ax, ds: xr.Dataset | None, rows: pd.DataFrame, title: str) -> int:
    """Draw the leaders of one run (rows: one per leader of that run); returns how many."""
    ax.set_title(title)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    for side in ("left", "bottom"):
        ax.spines[side].set_visible(False)
    if ds is None:
        eventmaps.no_events(ax, "no run file")
        return 0
    times = observables.frame_times(ds)
    _outline(ax, ds, times[0], color="0.75", linewidth=0.8, linestyle="--")
    _outline(ax, ds, times[-1], color="0.6", linewidth=0.8)
    ids = ds["cell"].values
    for _, row in rows.iterrows():
        k = int(np.flatnonzero(ids == int(row["cell"]))[0])
        x = np.asarray(ds["x"].values[:, k], float)
        y = np.asarray(ds["y"].values[:, k], float)
        before_c, after_c = COLOURS[str(row["origin"])]
        before = np.isfinite(x) & (times <= row["onset_time"] + 1e-9)
        after = np.isfinite(x) & (times >= row["onset_time"] - 1e-9)
        ax.plot(x[before], y[before], color=before_c, linewidth=0.9)
        ax.plot(x[after], y[after], color=after_c, linewidth=0.9)
    if rows.empty:
        ax.text(0.5, 0.5, "no leader onsets", transform=ax.transAxes, ha="center", va="center",
                color=style.NOTE_COLOR, fontstyle="italic")
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    bx, by = x1 - SCALE_BAR - 0.04 * (x1 - x0), y0 + 0.04 * (y1 - y0)
    ax.plot([bx, bx + SCALE_BAR], [by, by], color="black", linewidth=2.5, solid_capstyle="butt")
    ax.text(bx + SCALE_BAR / 2, by + 0.015 * (y1 - y0), f"{SCALE_BAR:g} µm", ha="center",
            va="bottom", fontsize=8)
    return len(rows)


def tortuosity_panel(ax, table: pd.DataFrame, order: list[str]) -> dict[str, dict]:
    """Box and points of the leaders' tortuosity per substrate; returns {substrate: n, runs,
    border_pct}. Points black for border-origin, blue for interior-origin leaders."""
    rng = np.random.default_rng(0)  # the jitter only
    counts = {}
    for i, sub in enumerate(order):
        rows = table[table["substrate"] == sub]
        tort = rows["tortuosity"].astype(float).to_numpy()
        ok = np.isfinite(tort)
        n = int(len(rows))
        counts[sub] = {"n": n, "runs": int(rows["run"].nunique()),
                       "border_pct": 100.0 * float((rows["origin"] == "border").mean()) if n else np.nan}
        if ok.any():
            ax.boxplot(tort[ok], positions=[i], widths=0.5, showfliers=False,
                       medianprops=dict(color="black"), boxprops=dict(color="0.4"),
                       whiskerprops=dict(color="0.4"), capprops=dict(color="0.4"))
            for origin, (colour, _) in COLOURS.items():
                sel = ok & (rows["origin"].to_numpy() == origin)
                ax.scatter(i + rng.uniform(-0.15, 0.15, sel.sum()), tort[sel], s=9, color=colour,
                           alpha=0.7, zorder=3, linewidth=0)
    ticks = []
    for sub in order:
        c = counts[sub]
        ticks.append(f"{style.level_tick(sub, 'substrate')}\nn = {c['n']} ({c['runs']} runs)\n"
                     + (f"border-origin {c['border_pct']:.0f} %" if c["n"] else "no events"))
    ax.set_xticks(range(len(order)), ticks)
    ax.set_xlim(-0.6, len(order) - 0.4)
    ax.set_xlabel(style.group_label("substrate"))
    ax.set_ylabel("tortuosity: path length / net displacement (1)")
    if (table["tortuosity"].astype(float) > 0).any():
        ax.set_yscale("log")
    return counts


def figure(onsets_csv, runs):
    """The figure (not saved). onsets_csv: path or DataFrame; runs: run paths or Datasets."""
    table = leaders(read_onsets(onsets_csv))
    first = _first_runs(runs)
    order = style.order_levels(list(first) + list(table["substrate"]), "substrate")
    with style.style():
        fig = style.new_figure((4.0 * len(order) + 4.5, 5.4))
        axes = fig.subplots(1, len(order) + 1, width_ratios=[1.0] * len(order) + [1.1])
        for ax, sub, label in zip(axes, order, "abcdefgh"):
            ds = _open(first[sub]) if sub in first else None
            seed = int(ds.attrs.get("seed", 0)) if ds is not None else None
            rows = table[(table["substrate"] == sub) & (table["seed"] == seed)]
            trajectory_panel(ax, ds, rows, f"{style.level_tick(sub, 'substrate')}, seed {seed}: "
                                           f"{len(rows)} leaders, 0-{_end(ds):g} h")
            style.panel_label(ax, label)
        tortuosity_panel(axes[-1], table, order)
        style.panel_label(axes[-1], "abcdefgh"[len(order)])
        handles = [
            _line("black", "border-origin, before onset"), _line(style.BORN_COLOR, "border-origin, after"),
            _line(style.SEEDED_COLOR, "interior-origin, before onset"),
            _line(style.EXP_COLOR, "interior-origin, after"),
            _line("0.75", "border at start", "--"), _line("0.6", "border at end")]
        fig.legend(handles=handles, loc="outside lower center", ncols=6, frameon=False)
        fig.suptitle("Fig. 5 (reproduction): leader trajectories and tortuosity per substrate")
        axes[-1].set_title(textwrap.fill(CLAIM, 70), color=style.CLAIM_COLOR, fontsize=8)
        return fig


def _end(ds) -> float:
    return float(observables.frame_times(ds)[-1]) if ds is not None else float("nan")


def _line(colour, label, ls="-"):
    return Line2D([], [], color=colour, linestyle=ls, label=label)


def make(onsets_csv, runs, out_png, out_pdf) -> list[str]:
    """Write Fig. 5 (PNG and PDF, atomically); returns the written paths."""
    return style.save_figure(figure(onsets_csv, runs), out_png, out_pdf)
