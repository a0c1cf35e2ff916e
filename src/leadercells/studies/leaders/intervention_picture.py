"""The data of one picture of an intervention (results/figures/leaders_interventions.png): the
sheet at a replayed frame around one target, as recorded (control) and as changed (an arm),
and every replica's path of the target in both arms with its onset (issue 30, part 3).
Units: um, h."""

from __future__ import annotations

import numpy as np

from .intervention_traces import arm_run
from .interventions import ORDER_RADIUS, arm_checkpoint, sampled_cells
from .replays import load_frame, replay_hours, replica_onsets


def picture_run(runs):
    """Of a list of planned runs (`planning.experiments.Run`): the run of the interventions
    figure's picture, the first run of the middle substrate."""
    subs = list(dict.fromkeys(run.substrate for run in runs))
    return next(run for run in runs if run.substrate == subs[len(subs) // 2])


def picture_data(ds, name: str, at: float, arm: str, dose: float, replicas: int,
                 horizon_min: float, min_duration: float, width: float, depth: float,
                 history: float = 1.0) -> dict:
    """For the most convex first-onset candidate of the frame at ``at`` h of one run Dataset:
    ``xy`` (N, 2) the sheet at the frame, ``xy_arm`` the arm's changed sheet, ``changed`` (N,)
    bool the cells the arm changed (position or eta), ``target`` its row, ``normal``, and per arm
    ``paths`` (replicas, T, 2) the target's path and ``onset`` (replicas,) bool within
    ``horizon_min`` min; ``cell``, ``H`` (1/um), ``run``, ``time``, ``arm``, ``dose``."""
    from ...measure.events.frame import outward_directions
    from ...measure.events.runfile import run_arrays

    frame = load_frame(ds, at, [horizon_min], min_duration, history, name)
    f = run_arrays(ds, name).frame(frame.index)
    normals = outward_directions(f, f["xy"][~f["detached"]].mean(axis=0))
    cell = int(sampled_cells(frame, 1)[0])
    normal = normals[int(np.searchsorted(f["ids"], cell))]
    st = frame.checkpoint.state
    new = arm_checkpoint(frame, cell, arm, dose, normal, width, depth).state
    same = np.isin(st.ids, new.ids)
    changed = np.zeros(st.n, dtype=bool)
    if new.n == st.n:
        changed = (new.x != st.x).any(axis=1) | (new.eta != st.eta).any(axis=1)
    hours = replay_hours([horizon_min], min_duration, frame.params.record_interval)
    out = {"run": name, "time": frame.time, "cell": cell, "arm": arm, "dose": float(dose),
           "H": float(frame.H[frame.cells == cell][0]), "xy": st.x, "xy_arm": new.x,
           "kept": same, "changed": changed, "target": int(np.flatnonzero(st.ids == cell)[0]),
           "normal": normal, "radius": ORDER_RADIUS, "horizon_min": horizon_min}
    for a, d in (("control", 0.0), (arm, dose)):
        paths, onset = [], []
        for r in range(replicas):
            rep = arm_run(frame, cell, a, d, normal, r, hours, width, depth)
            n = int(round(horizon_min / 60.0 / frame.params.record_interval))
            paths.append(np.stack([rep["x"].values[:n + 1, cell],
                                   rep["y"].values[:n + 1, cell]], axis=1))
            onset.append(bool(replica_onsets(rep, np.array([cell]), [horizon_min],
                                             min_duration)[horizon_min][0]))
        out[f"paths_{'control' if a == 'control' else 'arm'}"] = np.array(paths)
        out[f"onset_{'control' if a == 'control' else 'arm'}"] = np.array(onset)
    return out
