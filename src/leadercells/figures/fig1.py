"""Fig. 1 and Table 1: the monolayer at 16 h, and the seeding statistics at t = 0 (paper Fig. 1).

(a) The 21 kPa monolayer at 16 h (first seed): seeded cells (birth_time == 0) blue, cells born by
    division green, leaders magenta; a zoom on one interior cell (cyan), its six sector
    neighbours (red) and the 60-degree sector lines.
(b) Distance from each cell to its sector neighbours at t = 0, per substrate, pooled over seeds,
    with the fitted normal (model, black) and the Table 1 normal (paper, red dashed).
(c) The same for the angle between neighbours.

Table 1 itself (the model's seeding beside the paper's, ``table1.csv``; docs/model.md section 10,
claim 11) is computed by ``measure.table1``; panels (b) and (c) draw its fits. ``sheet`` draws
panel (a) alone for any one run (the README's picture, rule sheet_figure).
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr
from matplotlib.collections import EllipseCollection
from matplotlib.lines import Line2D
from scipy import stats as sps
from scipy.spatial import cKDTree

from .. import measure
from ..measure import reference as refs
from . import style


def frame_at(ds: xr.Dataset, t: float) -> dict:
    """``measure.frame`` (alive cells of the frame nearest t), plus ``born`` (birth_time > 0)."""
    fr = measure.frame(ds, t)
    if "birth_time" in ds:
        birth = ds["birth_time"].sel(cell=fr["ids"]).values
    else:
        birth = np.zeros(len(fr["ids"]))
    fr["born"] = np.asarray(birth, float) > 0
    return fr


def _border_loop(fr: dict) -> np.ndarray:
    return measure.border_polygon(fr["xy"], fr["border_rank"])


def _focus_cell(fr: dict, r_cut: float) -> tuple[int, np.ndarray] | None:
    """An interior cell with all six sector neighbours, the nearest such to the centroid, and
    its neighbours' indices (one per 60-degree sector)."""
    xy = fr["xy"]
    nb = measure.sector_neighbours(xy, r_cut)
    ok = (fr["border_rank"] < 0) & ~fr["detached"] & (nb >= 0).all(axis=1)
    if not ok.any():
        return None
    cand = np.flatnonzero(ok)
    i = int(cand[np.argmin(np.hypot(*(xy[cand] - xy.mean(axis=0)).T))])
    return i, nb[i]


def cell_diameter(xy: np.ndarray) -> float:
    """Drawing size of a cell: 0.85 x the median nearest-neighbour distance (um)."""
    if len(xy) < 2:
        return 10.0
    d, _ = cKDTree(xy).query(xy, k=2)
    return 0.85 * float(np.median(d[:, 1]))


def cell_colours(frame: dict) -> np.ndarray:
    col = np.where(frame["born"], style.BORN_COLOR, style.SEEDED_COLOR).astype(object)
    col[frame["leader"]] = style.LEADER_COLOR
    return col


def draw_cells(ax, xy: np.ndarray, size: float, colours, zorder=2, alpha=1.0):
    """Cells as discs of diameter ``size`` in data units (um)."""
    coll = EllipseCollection(np.full(len(xy), size), np.full(len(xy), size), np.zeros(len(xy)),
                             units="xy", offsets=xy, offset_transform=ax.transData,
                             facecolors=list(colours), edgecolors="none", zorder=zorder,
                             alpha=alpha)
    ax.add_collection(coll)


def _panel_a(ax, ax_zoom, ax_key, ds, substrate: str, n_seeds: int | None, t: float, r_cut: float,
             label: str | None = "a"):
    frame = frame_at(ds, t)
    xy = frame["xy"]
    size = cell_diameter(xy)
    draw_cells(ax, xy, size, cell_colours(frame))
    loop = _border_loop(frame)
    if len(loop) >= 3:
        closed = np.vstack([loop, loop[:1]])
        ax.plot(closed[:, 0], closed[:, 1], color="0.4", lw=0.6, zorder=1)
    pad = 2 * size
    ax.set_xlim(xy[:, 0].min() - pad, xy[:, 0].max() + pad)
    ax.set_ylim(xy[:, 1].min() - pad, xy[:, 1].max() + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (µm)")
    ax.set_ylabel("y (µm)")
    seed = ds.attrs.get("seed", "?")
    n_border = int((frame["border_rank"] >= 0).sum())
    of_n = f" (first of n = {n_seeds} seeds)" if n_seeds is not None else " (one run)"
    ax.set_title(f"{style.level_tick(substrate, 'substrate')}, t = {frame['time']:g} h, "
                 f"seed {seed}{of_n}\n{len(xy)} cells: "
                 f"{int((~frame['born']).sum())} seeded, {int(frame['born'].sum())} born; "
                 f"{int(frame['leader'].sum())} leaders of {n_border} border cells")
    if label:
        style.panel_label(ax, label)

    key = [Line2D([], [], ls="", marker="o", color=c, label=lab) for c, lab in
           ((style.SEEDED_COLOR, "seeded cell (birth at t = 0)"),
            (style.BORN_COLOR, "born by division"),
            (style.LEADER_COLOR, "leader (border, H < -Hmax)"),
            (style.FOCUS_COLOR, "cell shown in the zoom"),
            (style.NEIGHBOUR_COLOR, "its sector neighbours"))]
    key.append(Line2D([], [], color="0.4", lw=0.8, label="border loop"))
    ax_key.axis("off")
    ax_key.legend(handles=key, loc="center left", frameon=False, borderaxespad=0)

    found = _focus_cell(frame, r_cut)
    if found is None:
        ax_zoom.axis("off")
        ax_zoom.text(0.5, 0.5, "no interior cell with\nsix sector neighbours", ha="center",
                     va="center", transform=ax_zoom.transAxes, color=style.NOTE_COLOR)
        return
    i, nb = found
    others = np.ones(len(xy), bool)
    others[np.r_[i, nb]] = False
    draw_cells(ax_zoom, xy[others], size, cell_colours(frame)[others], alpha=0.45)
    draw_cells(ax_zoom, xy[nb], size, [style.NEIGHBOUR_COLOR] * len(nb), zorder=4)
    draw_cells(ax_zoom, xy[[i]], size, [style.FOCUS_COLOR], zorder=4)
    c = xy[i]
    for s in range(6):
        a = math.radians(60 * s)
        ax_zoom.plot([c[0], c[0] + r_cut * math.cos(a)], [c[1], c[1] + r_cut * math.sin(a)],
                     color="0.25", lw=0.7, ls="--", zorder=3)
    for j in nb:
        ax_zoom.plot([c[0], xy[j, 0]], [c[1], xy[j, 1]], color="darkred", lw=0.9, zorder=5)
    circle = np.linspace(0, 2 * np.pi, 200)
    ax_zoom.plot(c[0] + r_cut * np.cos(circle), c[1] + r_cut * np.sin(circle), color="0.25",
                 lw=0.6, ls=":", zorder=3)
    half = 1.2 * r_cut
    ax_zoom.set_xlim(c[0] - half, c[0] + half)
    ax_zoom.set_ylim(c[1] - half, c[1] + half)
    ax_zoom.set_aspect("equal")
    ax_zoom.set_xlabel("x (µm)")
    ax_zoom.set_ylabel("y (µm)")
    ax_zoom.set_title(f"zoom (box in {label or 'the sheet'}): six 60° sectors,\n"
                      f"nearest cell per sector within {r_cut:g} µm (dotted)", fontsize=8)
    ax.indicate_inset_zoom(ax_zoom, edgecolor="black", linewidth=1.3, alpha=1.0)


def _histogram(ax, values, fit, paper, bins, unit, n_seeds, noun):
    ax.hist(values, bins=bins, density=True, color="0.8", edgecolor="0.55", lw=0.4)
    grid = np.linspace(bins[0], bins[-1], 400)
    if all(map(np.isfinite, fit)) and fit[1] > 0:
        ax.plot(grid, sps.norm.pdf(grid, *fit), color=style.MODEL_COLOR, lw=1.3)
    text = [f"model: {fit[0]:.2f} ± {fit[1]:.2f} {unit}"]
    mu, sd = paper
    if mu is not None and sd is not None and sd > 0:
        ax.plot(grid, sps.norm.pdf(grid, mu, sd), color=style.EXP_COLOR, lw=1.2, ls="--")
        text.append(f"paper (Table 1): {mu:g} ± {sd:g} {unit}")
    else:
        text.append("paper (Table 1): not given")
    text.append(f"n = {n_seeds} seeds, {len(values)} {noun}")
    ax.text(0.98, 0.97, "\n".join(text), transform=ax.transAxes, ha="right", va="top",
            fontsize=7, bbox={"boxstyle": "round,pad=0.25", "fc": "white", "ec": "0.8",
                              "alpha": 0.85})
    ax.set_xlim(bins[0], bins[-1])


def make(run_paths_by_substrate: dict, out_png, out_pdf, table=None, reference=None,
         t: float = 16.0, substrate_a: str = "21kPa", r_cut: float | None = None) -> list[str]:
    """Write Fig. 1 (PNG at 200 dpi and PDF, both or neither) from the runs and Table 1.

    run_paths_by_substrate: {substrate: [run .nc paths or Datasets, one per seed]}, or a flat
    list of runs (grouped by their ``substrate`` attribute); panel (a) shows the first run of
    ``substrate_a`` (else of the first substrate) at time ``t``, the run with the lowest seed.
    table: Table 1 of the same runs (``measure.table1``; the table1.csv path or its DataFrame),
    whose fits panels (b) and (c) draw; None computes it. reference: None (shipped defaults), a
    reference.yaml path or its dict (Table 1 values). r_cut: sector-neighbour cutoff (um);
    default the runs' ``params`` r_cut, else 35. Returns the paths written.
    """
    ref = refs.as_reference(reference)
    runs = measure.runs_by_substrate(run_paths_by_substrate)
    if not runs:
        raise ValueError("fig1.make: no runs given")
    order = style.order_levels(runs, "substrate")
    if r_cut is None:
        r_cut = float(measure.run_params(runs[order[0]][0]).get("r_cut", measure.DEFAULT_R_CUT))
    paper = {s: ref["seeding"].get(s, {}) or {} for s in order}
    if table is None:
        table = measure.table1(runs, paper, r_cut)
    table = style.read_table(table).set_index("substrate")
    missing = [s for s in order if s not in table.index]
    if missing:
        raise ValueError(f"fig1.make: Table 1 has no row for substrate(s) {missing}")
    seeding = {s: measure.seeding_sample(runs[s], r_cut) for s in order}

    sub_a = substrate_a if substrate_a in runs else order[0]
    ncol = len(order)
    with style.style():
        fig = style.new_figure((9.0 + 2.9 * ncol, 8.0))
        left, right = fig.subfigures(1, 2, width_ratios=[9.0, 2.9 * ncol])
        gs = left.add_gridspec(2, 2, width_ratios=[2.3, 1.4], height_ratios=[0.45, 1.0])
        ax_a = left.add_subplot(gs[:, 0])
        ax_key = left.add_subplot(gs[0, 1])
        ax_zoom = left.add_subplot(gs[1, 1])
        _panel_a(ax_a, ax_zoom, ax_key, runs[sub_a][0], sub_a, len(runs[sub_a]), t, r_cut)

        axes = right.subplots(2, ncol, squeeze=False)
        d_bins = np.arange(0.0, r_cut + 1.0, 1.0)
        a_max = max(180.0, *(float(np.percentile(seeding[s]["angles"], 99.5))
                             for s in order if len(seeding[s]["angles"])))
        a_bins = np.arange(0.0, 5.0 * math.ceil(a_max / 5.0) + 5.0, 5.0)
        for j, s in enumerate(order):
            row = table.loc[s]
            _histogram(axes[0, j], seeding[s]["distances"],
                       (row["distance_mean_um"], row["distance_sd_um"]),
                       (paper[s].get("distance_mean_um"), paper[s].get("distance_sd_um")),
                       d_bins, "µm", len(runs[s]), "distances")
            _histogram(axes[1, j], seeding[s]["angles"],
                       (row["angle_mean_deg"], row["angle_sd_deg"]),
                       (paper[s].get("angle_mean_deg"), paper[s].get("angle_sd_deg")),
                       a_bins, "°", len(runs[s]), "angles")
            title = f"{style.level_tick(s, 'substrate')}, t = 0 h"
            axes[0, j].set_title(title)
            axes[1, j].set_title(title)
            axes[0, j].set_xlabel("distance to sector neighbour (µm)")
            axes[1, j].set_xlabel("angle between neighbours (°)")
        axes[0, 0].set_ylabel("probability density (1/µm)")
        axes[1, 0].set_ylabel("probability density (1/°)")
        style.panel_label(axes[0, 0], "b")
        style.panel_label(axes[1, 0], "c")
        right.legend(handles=[
            Line2D([], [], color="0.8", lw=6, label="model, pooled over seeds"),
            Line2D([], [], color=style.MODEL_COLOR, lw=1.3, label="normal fit (model)"),
            Line2D([], [], color=style.EXP_COLOR, lw=1.2, ls="--",
                   label="normal from Table 1 (paper, experiment)")],
            loc="outside lower center", ncols=3, frameon=False)
        fig.suptitle("Fig. 1 (reproduction): the monolayer at 16 h and the seeding statistics "
                     "at t = 0 h")
        return style.save_figure(fig, out_png, out_pdf)


def sheet(run, out_png, out_pdf=None, t: float = 16.0, r_cut: float | None = None) -> list[str]:
    """One simulated sheet at time ``t`` (h): panel (a) of Fig. 1 alone, with its key and zoom, for
    the README (rule sheet_figure, results/figures/sheet_16h.png). run: a run file path or its
    Dataset (substrate and seed from its attributes); r_cut (um): default the run's ``params``
    r_cut. Beside it the seeding of Table 1 (paper) and of the run. Returns the paths written."""
    ((substrate, (ds,)),) = measure.runs_by_substrate([run]).items()
    params = measure.run_params(ds)
    if r_cut is None:
        r_cut = float(params.get("r_cut", measure.DEFAULT_R_CUT))
    paper = refs.TABLE1.get(substrate)
    seeded = len(measure.frame(ds, 0.0)["xy"])
    shown = measure.frame(ds, t)["time"]              # the recorded frame nearest t
    with style.style():
        fig = style.new_figure((9.0, 6.4))
        gs = fig.add_gridspec(2, 2, width_ratios=[2.3, 1.4], height_ratios=[0.45, 1.0])
        ax, ax_key, ax_zoom = fig.add_subplot(gs[:, 0]), fig.add_subplot(gs[0, 1]), fig.add_subplot(gs[1, 1])
        _panel_a(ax, ax_zoom, ax_key, ds, substrate, None, t, r_cut, label=None)
        seeding = f"seeded {seeded} cells at 0 h"
        if paper is not None:
            seeding += (f" (Table 1 of the paper: {paper['n_cells']} cells in a "
                        f"{paper['diameter_um']:g} µm disc)")
        fig.suptitle(f"A simulated sheet at {shown:g} h (model, one run, as the paper's Fig. 1a)\n"
                     f"{seeding}")
        return style.save_figure(fig, out_png, out_pdf)
