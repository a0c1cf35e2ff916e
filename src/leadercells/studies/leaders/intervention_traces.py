"""What an intervention does over time and around it (issue 30, part 3): for one replica of an
arm beside the control with the same streams (`interventions`), the time course of the target's
own density rho/rho0, of the followers' outward velocity and of the divisions near it
(`intervention_traces`: how long a change holds, whether division follows), and the change of
onset of the untreated border cells by distance from the target (`spillover`: how far apart two
targets must be to be treated in the same replica). Units: um, h, um/h."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ...core.restart import continue_run
from .interventions import ORDER_RADIUS, arm_checkpoint
from .replays import Frame, replay_hours, replica_onsets, replica_streams

TRACE_COLUMNS = ["arm", "dose", "replica", "time", "rho_ratio", "v_out_followers",
                 "births_near"]


def arm_run(frame: Frame, cell: int, arm: str, dose: float, normal, replica: int, hours: float,
            width: float, depth: float):
    ck = arm_checkpoint(frame, cell, arm, dose, normal, width, depth)
    n0 = frame.checkpoint.state.next_id
    born = np.flatnonzero(ck.state.ids >= n0)
    born = born[np.argsort(ck.state.ids[born])]
    parent = np.concatenate([frame.parent[:n0], ck.state.parent[born]])
    birth = np.concatenate([frame.birth[:n0], ck.state.birth[born]])
    return continue_run(ck, frame.params, frame.substrate, frame.seed, frame.stream, hours,
                        parent, birth, "full", replica_streams(frame, replica), checkpoints=False)


def intervention_traces(frame: Frame, cell: int, normal, arms, replicas: int, hours: float,
                        width: float, depth: float, radius: float = ORDER_RADIUS) -> pd.DataFrame:
    """Per (arm, dose) of ``arms`` (the control first), replica and recorded frame of a run of
    ``hours`` h from ``frame``: ``rho_ratio`` (the target's rho/rho0, as the model's noise and
    division see it), ``v_out_followers`` (um/h, the mean velocity along the target's outward
    ``normal`` at the frame of the cells within ``radius`` of the target, the target left
    out) and ``births_near`` (cells born since the frame within ``radius`` of the target)."""
    normal = np.asarray(normal, float)
    rho0 = frame.params.rho0
    rows = []
    for arm, dose in arms:
        for r in range(replicas):
            ds = arm_run(frame, cell, arm, dose, normal, r, hours, width, depth)
            x, y = ds["x"].values, ds["y"].values
            vx, vy = ds["vx"].values, ds["vy"].values
            rho = ds["density"].values
            ids = np.asarray(ds["cell"].values)
            c = int(np.searchsorted(ids, cell))
            born = np.asarray(ds["birth_time"].values) > frame.time + 1e-9
            for k, t in enumerate(np.asarray(ds["time"].values)):
                d = np.hypot(x[k] - x[k, c], y[k] - y[k, c])
                near = np.isfinite(d) & (d < radius)
                near[c] = False
                v_out = vx[k, near] * normal[0] + vy[k, near] * normal[1]
                rows.append({"arm": arm, "dose": float(dose), "replica": r, "time": float(t),
                             "rho_ratio": float(rho[k, c] / rho0),
                             "v_out_followers": float(v_out.mean()) if v_out.size else np.nan,
                             "births_near": int((near & born).sum())})
    return pd.DataFrame(rows, columns=TRACE_COLUMNS)


def spillover(frame: Frame, cell: int, normal, arm: str, dose: float, replicas: int,
              horizons_min, min_duration: float, width: float, depth: float,
              edges=(0.0, 25.0, 50.0, 100.0, 200.0, 400.0, np.inf)) -> pd.DataFrame:
    """The change of onset of every other target cell of ``frame`` when ``cell`` alone is treated
    (``arm`` at ``dose``, the same replica streams as the control), by its distance (um) from the
    treated cell at the frame: per distance bin (``edges``) and horizon, ``delta_p`` (the mean
    paired change), ``changed`` (the share of pairs whose outcome differs: the divergence the
    treatment spreads, chaos included) and ``n`` pairs."""
    hours = replay_hours(horizons_min, min_duration, frame.params.record_interval)
    st = frame.checkpoint.state
    xy = dict(zip(st.ids.tolist(), st.x))
    others = frame.cells[frame.cells != cell]
    dist = np.array([np.hypot(*(xy[int(o)] - xy[int(cell)])) for o in others])
    diffs = {h: [] for h in horizons_min}
    for r in range(replicas):
        hit = {a: replica_onsets(arm_run(frame, cell, a, d, normal, r, hours, width, depth),
                                 others, horizons_min, min_duration)
               for a, d in (("control", 0.0), (arm, dose))}
        for h in horizons_min:
            diffs[h].append(hit[arm][h].astype(int) - hit["control"][h].astype(int))
    b = np.digitize(dist, edges[1:-1])
    rows = []
    for h in horizons_min:
        D = np.array(diffs[h])                                    # (replicas, others)
        for i in range(len(edges) - 1):
            sel = D[:, b == i]
            rows.append({"arm": arm, "dose": float(dose), "horizon_min": h,
                         "d_low": edges[i], "d_high": edges[i + 1], "n": int(sel.size),
                         "delta_p": float(sel.mean()) if sel.size else np.nan,
                         "changed": float((sel != 0).mean()) if sel.size else np.nan})
    return pd.DataFrame(rows)


# ---- over run files: the first run of each substrate, the largest dose of every arm ----------

#: per run: the targets traced (the most convex first), the replicas, the hours of a trace
TRACE_CELLS, TRACE_REPLICAS, TRACE_HOURS = 2, 2, 2.0


def _file_job(job):
    from ...core.io import read_dataset
    from ...measure.events.frame import outward_directions
    from ...measure.events.runfile import run_arrays
    from .interventions import sampled_cells
    from .replays import load_frame

    path, name, cfg = job
    ds = read_dataset(path)
    at = cfg["frames"][0]
    frame = load_frame(ds, at, cfg["horizons_min"], cfg["leader_min_duration"], cfg["history"],
                       name)
    f = run_arrays(ds, name).frame(frame.index)
    normals = outward_directions(f, f["xy"][~f["detached"]].mean(axis=0))
    normal = dict(zip(f["ids"].tolist(), normals))
    arms = [(a, float(d)) for a, doses in cfg["arms"].items() for d in doses]
    strongest = [(a, max(float(d) for d in doses)) for a, doses in cfg["arms"].items() if doses]
    traces, spill = [], []
    for cell in sampled_cells(frame, cfg["cells"])[:TRACE_CELLS]:
        cell = int(cell)
        ids = {"run": name, "substrate": frame.substrate, "cell": cell}
        traces.append(intervention_traces(frame, cell, normal[cell], [("control", 0.0)] + arms,
                                          TRACE_REPLICAS, TRACE_HOURS, cfg["behind_width"],
                                          cfg["behind_depth"]).assign(**ids))
        for arm, dose in strongest:
            spill.append(spillover(frame, cell, normal[cell], arm, dose, cfg["replicas"],
                                   cfg["horizons_min"], cfg["leader_min_duration"],
                                   cfg["behind_width"], cfg["behind_depth"]).assign(**ids))
    return pd.concat(traces, ignore_index=True), pd.concat(spill, ignore_index=True)


def trace_files(paths, names, substrates, cfg: dict, processes: int = 1):
    """`intervention_traces` (every arm and dose, `TRACE_REPLICAS` replicas, `TRACE_HOURS` h)
    and `spillover` (every arm at its largest dose, cfg['replicas'] replicas) of the first
    `TRACE_CELLS` sampled targets at cfg['frames'][0] of the first run of each substrate
    (``substrates`` names each path's): two tables (traces, spill-over by distance)."""
    from ...measure.events.files import map_run_files

    first = {}
    for path, name, sub in zip(paths, names, substrates):
        first.setdefault(sub, (path, name))
    parts = map_run_files(_file_job, [p for p, _ in first.values()],
                          [n for _, n in first.values()], cfg, processes)
    return (pd.concat([p[0] for p in parts], ignore_index=True),
            pd.concat([p[1] for p in parts], ignore_index=True))
