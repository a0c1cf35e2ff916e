"""The finger measure of a run Dataset (docs/netcdf.md): the summary columns ``FINGER_COLUMNS`` at
one frame (``fingers_of_run``), every protrusion of a frame (``frame_protrusions``) and the fingers
followed over the frames of a run (``finger_lifetimes``). The array functions are
``finger_measure``; docs/morphology.md, "Fingers by length, width and cells"."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ..config.params import ConfigError
from .columns import FINGER_COLUMNS
from .fields import piv_frames, run_params, velocity_grid
from .finger_measure import frame_fingers, protrusions, track_tips
from .front import roughness, velocity_correlation_length
from .morphology import hole_area_pct
from .observables import border_polygon, frame, frame_times

__all__ = ["FINGER_COLUMNS", "cell_length", "correlation_curve", "finger_lifetimes",
           "fingers_of_run", "frame_protrusions", "protrusion_rows"]

#: The default cell length d (um) of the finger measure (analysis.finger_cell_length).
DEFAULT_CELL_LENGTH = 20.0


def cell_length(analysis: Mapping | None) -> float:
    """d (um): analysis.finger_cell_length, default 20. ConfigError unless a number > 0."""
    v = (analysis or {}).get("finger_cell_length", DEFAULT_CELL_LENGTH)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v) or v <= 0:
        raise ConfigError(f"analysis.finger_cell_length: expected a number > 0 (um), got {v!r}")
    return float(v)


def _velocities(ds, t: float, piv_interval: float):
    """The two PIV frames around t and a function giving the displacement velocity (um/h) of cells
    by id (NaN for a cell missing from either frame)."""
    times = frame_times(ds)
    k = int(np.argmin(np.abs(times - t)))
    i0, i1 = piv_frames(times, float(times[k]), piv_interval)
    f0, f1 = frame(ds, times[i0]), frame(ds, times[i1])
    dt = float(f1["time"] - f0["time"])

    def of(ids):
        out = np.full((len(ids), 2), np.nan)
        p0 = dict(zip(f0["ids"].tolist(), range(len(f0["ids"]))))
        p1 = dict(zip(f1["ids"].tolist(), range(len(f1["ids"]))))
        for n, i in enumerate(np.asarray(ids).tolist()):
            if i in p0 and i in p1:
                out[n] = (f1["xy"][p1[i]] - f0["xy"][p0[i]]) / dt
        return out

    return f0, f1, dt, of


def frame_protrusions(ds, t: float, analysis: Mapping, velocities: bool = True):
    """Every protrusion (``finger_measure.protrusions``) of the frame nearest t (h), with the loop
    cells' displacement velocities over analysis.piv_interval if `velocities`. Returns (the
    protrusions, the frame dict, the loop (L, 2) um)."""
    d = cell_length(analysis)
    f = frame(ds, t)
    on = np.flatnonzero(f["border_rank"] >= 0)
    order = on[np.argsort(f["border_rank"][on], kind="stable")]
    loop = border_polygon(f["xy"], f["border_rank"])
    interior = f["xy"][(f["border_rank"] < 0) & ~f["detached"]]
    loop_v = None
    if velocities:
        loop_v = _velocities(ds, t, float(analysis["piv_interval"]))[3](f["ids"][order])
    prots = protrusions(loop, interior, d, f["leader"][order], loop_v)
    return prots, f, loop


def protrusion_rows(ds, t: float, analysis: Mapping) -> list[dict]:
    """One row per protrusion of the frame nearest t (h): time (h), kind, L, W (um), N, leader_at_tip,
    tip_speed, front_speed (um/h), tip_x, tip_y, base_x0, base_y0, base_x1, base_y1 (um)."""
    prots, f, _ = frame_protrusions(ds, t, analysis)
    return [{"time": f["time"], "kind": p["kind"], "L": p["L"], "W": p["W"], "N": p["N"],
             "leader_at_tip": p["leader_at_tip"], "tip_speed": p["tip_speed"],
             "front_speed": p["front_speed"], "tip_x": p["tip"][0], "tip_y": p["tip"][1],
             "base_x0": p["base"][0, 0], "base_y0": p["base"][0, 1],
             "base_x1": p["base"][1, 0], "base_y1": p["base"][1, 1]} for p in prots]


def correlation_curve(ds, t: float, analysis: Mapping) -> dict:
    """``front.velocity_correlation_length`` of the PIV field (analysis.piv_grid, piv_interval)
    around the frame nearest t (h), the sheet's centre the centroid of its attached cells."""
    f = frame(ds, t)
    grid = float(analysis["piv_grid"])
    f0, f1, dt, _ = _velocities(ds, t, float(analysis["piv_interval"]))
    X, Y, VX, VY, count = velocity_grid(f0["xy"], f1["xy"], f0["ids"], f1["ids"], dt, grid)
    occupied = count > 0
    attached = ~f["detached"]
    centre = f["xy"][attached].mean(axis=0) if attached.any() else f["xy"].mean(axis=0)
    return velocity_correlation_length(np.column_stack([X[occupied], Y[occupied]]),
                                       np.column_stack([VX[occupied], VY[occupied]]), centre,
                                       bin_width=grid)


def fingers_of_run(ds, t: float, analysis: Mapping) -> dict:
    """The ``FINGER_COLUMNS`` of a run Dataset at the frame nearest t (h).

    finger_count, spike_count, lobe_count, fingers_per_mm, finger_length, finger_width (um),
    finger_cells, finger_tip_speed_ratio, finger_leader_tip_pct (``finger_measure.frame_fingers``);
    front_roughness (um), front_mode, front_mode_amp (``front.roughness``);
    velocity_corr_length (um): the PIV field (analysis.piv_grid, piv_interval) of the frames
    around t, its radial expansion subtracted (``front.velocity_correlation_length``);
    hole_pct (% of the area inside the outer border): the holes of the sheet's alpha shape at
    the run's border_edge_max (``morphology.hole_area_pct``).
    """
    prots, f, loop = frame_protrusions(ds, t, analysis)
    per = frame_fingers(prots, loop)
    rough = roughness(loop)
    corr = correlation_curve(ds, t, analysis)
    values = {
        "finger_count": per["fingers"], "spike_count": per["spikes"], "lobe_count": per["lobes"],
        "fingers_per_mm": per["fingers_per_mm"], "finger_length": per["finger_L"],
        "finger_width": per["finger_W"], "finger_cells": per["finger_N"],
        "finger_tip_speed_ratio": per["tip_speed_ratio"],
        "finger_leader_tip_pct": per["leader_tip_pct"],
        "front_roughness": rough["w"], "front_mode": rough["mode"],
        "front_mode_amp": rough["mode_amp"], "velocity_corr_length": corr["length"],
        "hole_pct": hole_area_pct(f["xy"], float(run_params(ds).get("border_edge_max", 45.0))),
    }
    assert tuple(values) == FINGER_COLUMNS
    return values


def finger_lifetimes(ds, analysis: Mapping, times=None) -> list[dict]:
    """The fingers of a run followed over its frames (``finger_measure.track_tips``; a tip
    continues a track within 2 d of the tip before). times: the frames (h) to read (default:
    every frame of the run). Each track: start, end, lifetime (h), frames, tips."""
    d = cell_length(analysis)
    if times is None:
        times = frame_times(ds)
    frames = []
    for t in times:
        prots, _, _ = frame_protrusions(ds, float(t), analysis, velocities=False)
        tips = np.array([p["tip"] for p in prots if p["kind"] == "finger"]).reshape(-1, 2)
        frames.append((float(t), tips))
    return track_tips(frames, 2.0 * d)
