"""Event-centred maps, the building block of Figs 6-8: a field around future leaders or division
sites, per substrate and lag, as one example event, the average over all events, and the average
over their controls (the controls matched on the confounders, docs/events.md, where the maps
have them; else the random controls).

Input: the event maps (``results/events/maps.nc``): dims ``event`` ("onset" | "division"),
``substrate``, ``lag`` (min), ``group`` ("event" | "control" | "matched"), ``v`` (um, along the event's
outward direction, drawn up) and ``u`` (um, across); averaged maps ``order``, ``divergence``,
``vorticity`` (1/h), ``density_rel``, ``vx``, ``vy`` (um/h) over (event, substrate, lag, group, v,
u); counts ``n_events``, ``n_runs`` over (event, substrate, lag, group); the example event
``example_<quantity>`` over (event, substrate, lag, v, u) with ``example_run``, ``example_cell``
and ``example_time`` (h) over (event, substrate). NaN marks no data (outside the 100 um disc, no
event). Optionally the event table (``results/figures/events.csv``) supplies the event-minus-control
difference (against the same controls) and its 95 % interval printed under each average.

A panel without data says "no events" (none at this substrate and lag) or "no data" (events,
but no field value in the disc) instead of drawing an empty map.
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass

import numpy as np
import pandas as pd
import xarray as xr
from matplotlib.colors import Normalize
from matplotlib.patches import Circle

from . import style

MAP_DIMS = ("event", "substrate", "lag", "group", "v", "u")
COUNT_DIMS = ("event", "substrate", "lag", "group")
RADIUS = 100.0  # um, the disc of the maps
NO_EVENTS = "no events"
NO_DATA = "no data"  # events, but no field value within the disc at this lag
ROWS = ("example", "event", "control")
#: the maps' group drawn in the control row, in order of preference
CONTROL_GROUPS = ("matched", "control")


@dataclass(frozen=True)
class MapSpec:
    """What one event-map figure draws.

    event: "onset" | "division"; quantity: a map variable; lags: minutes, one column each;
    label: colour-bar label with units; centre: the colour scale is symmetric about it (at the
    98th percentile of the distance to it), None: from the 2nd to the 98th percentile of the
    drawn values (use a sequential cmap), or clim: fixed (low, high); arrows: velocity arrows (vx, vy) over the field; summary: the
    quantity of the event table whose difference is printed under each average (or None);
    noun: what an event is called in the n text ("onsets", "divisions").
    """

    event: str
    quantity: str
    lags: tuple[float, ...]
    label: str
    title: str
    claim: str
    centre: float | None = 0.0
    clim: tuple[float, float] | None = None
    arrows: bool = False
    summary: str | None = None
    noun: str = "events"
    cmap: str = "RdBu_r"


def load_maps(maps) -> xr.Dataset:
    """The event maps as given (Dataset) or read from a netCDF path; checks dims and variables."""
    ds = maps if isinstance(maps, xr.Dataset) else xr.load_dataset(maps)
    missing = [d for d in MAP_DIMS if d not in ds.dims]
    if missing:
        raise ValueError(f"event maps lack dimension(s) {missing}; expected {list(MAP_DIMS)}, "
                         f"got {list(ds.dims)}")
    need = ["n_events", "n_runs", "example_run", "example_cell", "example_time"]
    absent = [v for v in need if v not in ds.variables]
    if absent:
        raise ValueError(f"event maps lack variable(s) {absent}")
    return ds


def _summary_table(events_csv) -> pd.DataFrame | None:
    if events_csv is None:
        return None
    df = style.read_table(events_csv)
    need = {"substrate", "event", "lag_min", "quantity", "difference", "ci_low", "ci_high"}
    if not need <= set(df.columns):
        raise ValueError(f"event table lacks column(s) {sorted(need - set(df.columns))}")
    return df


def _difference_text(table: pd.DataFrame | None, spec: MapSpec, substrate: str, lag: float) -> str:
    if table is None or spec.summary is None:
        return ""
    row = table[(table["substrate"].astype(str) == substrate) & (table["event"] == spec.event)
                & np.isclose(table["lag_min"].astype(float), lag) & (table["quantity"] == spec.summary)]
    if "controls" in row:
        row = row[row["controls"] == CONTROL_GROUPS[0]]
    if row.empty or not np.isfinite(float(row["difference"].iloc[0])):
        return ""
    r = row.iloc[0]
    return f"Δ = {r['difference']:+.3f} [{r['ci_low']:.3f}, {r['ci_high']:.3f}]"


def _select(ds: xr.Dataset, spec: MapSpec, substrate: str, lag: float) -> dict:
    """The three maps (v, u) and their counts for one substrate and lag."""
    at = dict(event=spec.event, substrate=substrate)
    lag_at = dict(lag=lag)
    out = {"example": ds[f"example_{spec.quantity}"].sel(**at, **lag_at)}
    for group, name in (("event", "event"), ("control", _control_group(ds))):
        sel = dict(**at, **lag_at, group=name)
        out[group] = ds[spec.quantity].sel(**sel)
        out[f"n_{group}"] = int(ds["n_events"].sel(**sel))
        out[f"runs_{group}"] = int(ds["n_runs"].sel(**sel))
        if spec.arrows:
            out[f"{group}_v"] = (ds["vx"].sel(**sel), ds["vy"].sel(**sel))
    if spec.arrows:
        out["example_v"] = (ds["example_vx"].sel(**at, **lag_at), ds["example_vy"].sel(**at, **lag_at))
    return out


def _control_group(ds: xr.Dataset) -> str:
    groups = [str(g) for g in ds["group"].values]
    return next(g for g in CONTROL_GROUPS if g in groups)


def _norm(ds: xr.Dataset, spec: MapSpec, substrates) -> Normalize:
    if spec.clim is not None:
        return Normalize(*spec.clim)
    parts = [np.asarray(ds[name].sel(event=spec.event, substrate=list(substrates),
                                     lag=list(spec.lags)).values, float).ravel()
             for name in (spec.quantity, f"example_{spec.quantity}")]
    values = np.concatenate(parts)
    values = values[np.isfinite(values)]
    if spec.centre is None:  # a sequential scale over the 2nd-98th percentile
        if not values.size:
            return Normalize(0.0, 1.0)
        low, high = (float(v) for v in np.percentile(values, [2, 98]))
        return Normalize(low, high) if high > low else Normalize(low - 0.5, low + 0.5)
    dev = np.abs(values - spec.centre)
    half = float(np.percentile(dev, 98)) if dev.size else 1.0
    half = half if half > 0 else 1.0
    return Normalize(spec.centre - half, spec.centre + half)


def _arrow_scale(ds: xr.Dataset, spec: MapSpec) -> float:
    """um/h per um of arrow: the 98th-percentile speed drawn 20 um long (two grid steps)."""
    sp = np.hypot(ds["vx"].sel(event=spec.event).values, ds["vy"].sel(event=spec.event).values)
    sp = sp[np.isfinite(sp)]
    top = float(np.percentile(sp, 98)) if sp.size else 1.0
    return (top if top > 0 else 1.0) / 20.0


def no_events(ax, text: str = NO_EVENTS) -> None:
    """Mark an axes as having nothing to show."""
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", color=style.NOTE_COLOR,
            fontsize=9, fontstyle="italic")
    ax.set_xticks([])
    ax.set_yticks([])


def draw_map(ax, field: xr.DataArray, norm: Normalize, cmap: str, velocity=None,
             arrow_scale: float = 1.0, empty: str = NO_EVENTS):
    """One map (v, u) in the event's frame: outward up, the event cell magenta at the centre, the
    100 um circle dashed, optional velocity arrows (vx along u, vy along v). Returns the image,
    or None (and a panel saying ``empty``) when the map has no finite value."""
    values = np.asarray(field.transpose("v", "u").values, float)
    if not np.isfinite(values).any():
        no_events(ax, empty)
        return None
    u, v = np.asarray(field["u"].values, float), np.asarray(field["v"].values, float)
    du = float(np.median(np.diff(u))) if u.size > 1 else 1.0
    dv = float(np.median(np.diff(v))) if v.size > 1 else 1.0
    image = ax.imshow(np.ma.masked_invalid(values), origin="lower", cmap=cmap, norm=norm,
                      extent=(u[0] - du / 2, u[-1] + du / 2, v[0] - dv / 2, v[-1] + dv / 2),
                      interpolation="nearest")
    if velocity is not None:
        vx = np.asarray(velocity[0].transpose("v", "u").values, float)[::2, ::2]
        vy = np.asarray(velocity[1].transpose("v", "u").values, float)[::2, ::2]
        U, V = np.meshgrid(u[::2], v[::2])
        ok = np.isfinite(vx) & np.isfinite(vy)
        ax.quiver(U[ok], V[ok], vx[ok], vy[ok], angles="xy", scale_units="xy", scale=arrow_scale,
                  width=0.006, color="black")
    ax.add_patch(Circle((0, 0), RADIUS, fill=False, linestyle="--", linewidth=0.8, color="0.2"))
    ax.plot([0], [0], "o", color=style.LEADER_COLOR, markersize=6, markeredgecolor="black",
            markeredgewidth=0.5)
    ax.set_xlim(-RADIUS * 1.08, RADIUS * 1.08)
    ax.set_ylim(-RADIUS * 1.08, RADIUS * 1.08)
    ax.set_aspect("equal")
    ax.set_xticks([-100, 0, 100])
    ax.set_yticks([-100, 0, 100])
    return image


def _has_no_events(ds: xr.Dataset, spec: MapSpec, substrate: str, maps_at: dict, row: str) -> bool:
    """True if a panel is empty for want of events (not of data): no example event was chosen,
    or no event (control) counts at this lag."""
    if row == "example":
        return not _example_text(ds, spec, substrate).startswith("example:")
    return maps_at[f"n_{row}"] == 0


def lag_title(lag: float) -> str:
    return f"{lag:+g} min" if lag > 0 else f"{lag:g} min".replace("-", "−")


def _example_text(ds: xr.Dataset, spec: MapSpec, substrate: str) -> str:
    at = dict(event=spec.event, substrate=substrate)
    run = str(ds["example_run"].sel(**at).values)
    t = float(ds["example_time"].sel(**at).values)
    if not run or run == "nan" or not np.isfinite(t):
        return "example"
    return f"example: {run}, cell {int(ds['example_cell'].sel(**at).values)}, t = {t:.2f} h"


def figure(maps, spec: MapSpec, events_csv=None):
    """The figure (not saved): per substrate a block of three rows (example, event mean, control
    mean) by one column per lag, with n (events, runs) on every average."""
    ds = load_maps(maps)
    table = _summary_table(events_csv)
    absent = [lag for lag in spec.lags if not np.isclose(ds["lag"].values, lag).any()]
    if absent:
        raise ValueError(f"event maps have no lag(s) {absent} min; lags: {list(ds['lag'].values)}")
    substrates = style.order_levels([str(s) for s in ds["substrate"].values], "substrate")
    n_cols = len(spec.lags)
    with style.style():
        fig = style.new_figure((1.9 * n_cols + 1.4, 5.6 * max(1, len(substrates)) + 0.9))
        if not substrates:
            no_events(fig.subplots(1, 1))
        blocks = fig.subfigures(len(substrates), 1, squeeze=False)[:, 0] if substrates else []
        norm = _norm(ds, spec, substrates) if substrates else None
        scale = _arrow_scale(ds, spec) if spec.arrows else 1.0
        for block, substrate in zip(blocks, substrates):
            axes = block.subplots(3, n_cols, squeeze=False)
            images = []
            for col, lag in enumerate(spec.lags):
                maps_at = _select(ds, spec, substrate, float(lag))
                for row, name in enumerate(ROWS):
                    ax = axes[row, col]
                    empty = NO_EVENTS if _has_no_events(ds, spec, substrate, maps_at, name) \
                        else NO_DATA
                    images.append(draw_map(ax, maps_at[name], norm, spec.cmap,
                                           maps_at.get(f"{name}_v"), scale, empty))
                    # tick labels on the outer panels only (they are most of the drawing time)
                    ax.tick_params(labelbottom=row == len(ROWS) - 1, labelleft=col == 0)
                    if name != "example":
                        n, runs = maps_at[f"n_{name}"], maps_at[f"runs_{name}"]
                        what = spec.noun if name == "event" else "controls"
                        text = f"n = {n} {what}, {runs} runs"
                        if name == "event":
                            diff = _difference_text(table, spec, substrate, float(lag))
                            text += f"\n{diff}" if diff else ""
                        ax.set_xlabel(text, fontsize=7)
                    if row == 0:
                        ax.set_title(lag_title(float(lag)))
                axes[0, 0].set_ylabel("example\nv (µm)")
                axes[1, 0].set_ylabel("event mean\nv (µm)")
                axes[2, 0].set_ylabel(("matched " if _control_group(ds) == "matched" else "")
                                      + "control mean\nv (µm)")
            block.suptitle(f"{style.level_tick(substrate, 'substrate')}   "
                           f"({_example_text(ds, spec, substrate)}; u (µm) across, outward up)",
                           x=0.02, ha="left", fontweight="bold", fontsize=9)
            drawn = [im for im in images if im is not None]
            if drawn:
                block.colorbar(drawn[0], ax=axes, label=spec.label, shrink=0.8)
        fig.suptitle(spec.title)
        width = int(fig.get_figwidth() * 15)  # characters per line at 8 pt
        fig.supxlabel(textwrap.fill(spec.claim, width), x=0.01, ha="left", color=style.CLAIM_COLOR,
                      fontsize=8)
        return fig


def make(maps, spec: MapSpec, out_png, out_pdf, events_csv=None) -> list[str]:
    """Write the event-map figure as PNG and PDF (atomically); returns the written paths."""
    fig = figure(maps, spec, events_csv)
    # Lay the 36 panels out once, not once per file (the layout is half the drawing time).
    fig.get_layout_engine().execute(fig)
    fig.set_layout_engine("none")
    return style.save_figure(fig, out_png, out_pdf)
