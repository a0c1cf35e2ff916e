"""Leader onsets, divisions and lineages, found on the plain (time, cell) arrays of a run."""

from __future__ import annotations

import numpy as np
import pandas as pd

from .runfile import RunArrays

ONSET_COLUMNS = ["run", "substrate", "seed", "cell", "onset_time", "x", "y", "duration", "origin",
                 "path_length", "net_displacement", "tortuosity", "alive_start", "alive_end",
                 "origin_time"]
DIVISION_COLUMNS = ["run", "substrate", "seed", "time", "mother", "daughter1", "daughter2", "x", "y",
                    "mother_border"]


def leader_onsets(leader: np.ndarray, spacing: float, min_duration: float):
    """First onset of each cell: the first frame of its first unbroken stretch of leader frames
    lasting at least ``min_duration`` h, a stretch of k frames lasting k x ``spacing`` h (each
    frame stands for one record interval). ``leader`` (T, N) bool.

    Returns ``(frame (E,), cell (E,), duration (E,) h)`` sorted by frame then cell; ``duration`` is
    the length of that stretch (cut at the end of the record).
    """
    leader = np.asarray(leader, dtype=bool)
    need = int(np.ceil(min_duration / spacing - 1e-9))
    frames, cells, durations = [], [], []
    for c in np.flatnonzero(leader.any(axis=0)):
        flags = np.concatenate([[0], leader[:, c].astype(np.int8), [0]])
        edges = np.diff(flags)
        starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
        long = np.flatnonzero(ends - starts >= need)
        if long.size:
            s = starts[long[0]]
            frames.append(s), cells.append(c), durations.append((ends[long[0]] - s) * spacing)
    frames, cells, durations = np.array(frames, int), np.array(cells, int), np.array(durations, float)
    order = np.lexsort((cells, frames))
    return frames[order], cells[order], durations[order]


def lineage_cell(cell: int, k: int, alive: np.ndarray, parent: np.ndarray) -> int:
    """``cell`` if alive at frame ``k``, else its nearest ancestor alive then (-1 if none):
    a cell born after frame k takes its mother's place. ``alive`` (T, N), ``parent`` (N,)."""
    c = int(cell)
    while c >= 0 and not alive[k, c]:
        c = int(parent[c])
    return c


def origins(frames, cells, lag_frames: int, alive, border, parent):
    """Origin of each onset: whether the cell (or, if born since, the ancestor alive then) was a
    border cell ``lag_frames`` frames before its onset frame, the frame clipped at 0.

    ``frames``, ``cells`` (E,), ``alive``, ``border`` (T, N) bool, ``parent`` (N,).
    Returns ``(border_origin (E,) bool, origin_frame (E,) int)``."""
    out, at = np.zeros(len(frames), dtype=bool), np.maximum(np.asarray(frames) - lag_frames, 0)
    for e, (k, c) in enumerate(zip(at, cells)):
        a = lineage_cell(c, k, alive, parent)
        out[e] = a >= 0 and bool(border[k, a])
    return out, at


def tortuosity(xy: np.ndarray) -> tuple[float, float, float]:
    """``(path_length um, net_displacement um, tortuosity)`` of one trajectory ``xy`` (T, 2) um,
    NaN rows where the cell is not alive, over its frames alive (the cell's own id only, so a
    trajectory ends at the cell's division). tortuosity = path length / net displacement
    (>= 1; NaN if the net displacement is 0 or fewer than 2 frames)."""
    xy = np.asarray(xy, float)
    xy = xy[np.isfinite(xy).all(axis=1)]
    if xy.shape[0] < 2:
        return 0.0, 0.0, float("nan")
    path = float(np.hypot(*np.diff(xy, axis=0).T).sum())
    net = float(np.hypot(*(xy[-1] - xy[0])))
    return path, net, path / net if net > 0 else float("nan")


def divisions(parent: np.ndarray, birth_time: np.ndarray, alive: np.ndarray) -> pd.DataFrame:
    """One row per division: ``mother``, ``daughter1``, ``daughter2`` (column indices),
    ``time`` (h, the daughters' birth time), ``last_frame`` (the mother's last frame alive).
    ``parent`` (N,) column index or -1, ``birth_time`` (N,) h, ``alive`` (T, N) bool.
    ValueError if a mother does not have exactly two daughters."""
    parent = np.asarray(parent)
    kids = np.flatnonzero(parent >= 0)
    rows = []
    for m in np.unique(parent[kids]):
        d = np.sort(kids[parent[kids] == m])
        if d.size != 2:
            raise ValueError(f"cell column {m} has {d.size} daughters, expected 2")
        frames_alive = np.flatnonzero(alive[:, m])
        rows.append({"mother": int(m), "daughter1": int(d[0]), "daughter2": int(d[1]),
                     "time": float(birth_time[d[0]]),
                     "last_frame": int(frames_alive[-1]) if frames_alive.size else -1})
    cols = ["mother", "daughter1", "daughter2", "time", "last_frame"]
    return pd.DataFrame(rows, columns=cols).sort_values(["time", "mother"], ignore_index=True)


def tracked(cell: int, k: int, alive: np.ndarray, parent: np.ndarray, children: dict) -> list[int]:
    """The cells standing for ``cell`` at frame ``k``: itself if alive; its descendants alive at k
    if it has divided by then; else (not yet born) its nearest ancestor alive at k. ``alive``
    (T, N), ``parent`` (N,), ``children``: column -> list of daughter columns. [] if none."""
    c = int(cell)
    if alive[k, c]:
        return [c]
    out, todo = [], list(children.get(c, []))
    while todo:
        d = todo.pop()
        if alive[k, d]:
            out.append(d)
        else:
            todo.extend(children.get(d, []))
    if out:
        return sorted(out)
    a = lineage_cell(c, k, alive, parent)
    return [a] if a >= 0 else []


def children(parent: np.ndarray) -> dict:
    """Column -> list of daughter columns, from ``parent`` (N,) (column of the mother or -1)."""
    out: dict = {}
    for c in np.flatnonzero(parent >= 0):
        out.setdefault(int(parent[c]), []).append(int(c))
    return out


def division_windows(run: RunArrays, kids: dict) -> tuple[np.ndarray, np.ndarray]:
    """Per cell: the time it was born by division (NaN for seeded) and the time it divided (NaN)."""
    born = np.where(run.parent >= 0, run.birth_time, np.nan)
    divided = np.full(run.ids.size, np.nan)
    for m, d in kids.items():
        divided[m] = run.birth_time[d[0]]
    return born, divided


def find_events(run: RunArrays, cfg: dict) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Leader onsets and divisions of one run, as the rows of leader_onsets.csv and divisions.csv
    plus bookkeeping columns ``col`` / ``frame`` (onsets) and ``mother_col`` / ``frame``
    (divisions; the mother's last frame alive)."""
    alive = run.alive
    k_on, c_on, dur = leader_onsets(run.leader, run.spacing, cfg["leader_min_duration"])
    lag = int(round(cfg["origin_lag"] / run.spacing))
    is_border, at = origins(k_on, c_on, lag, alive, run.border, run.parent)
    rows = []
    for e, (k, c) in enumerate(zip(k_on, c_on)):
        path, net, tort = tortuosity(np.column_stack([run.x[:, c], run.y[:, c]]))
        span = np.flatnonzero(alive[:, c])
        rows.append({"run": run.name, "substrate": run.substrate, "seed": run.seed,
                     "cell": int(run.ids[c]), "onset_time": float(run.times[k]),
                     "x": float(run.x[k, c]), "y": float(run.y[k, c]), "duration": float(dur[e]),
                     "origin": "border" if is_border[e] else "interior", "path_length": path,
                     "net_displacement": net, "tortuosity": tort,
                     "alive_start": float(run.times[span[0]]), "alive_end": float(run.times[span[-1]]),
                     "origin_time": float(run.times[at[e]]), "col": int(c), "frame": int(k)})
    onsets = pd.DataFrame(rows, columns=ONSET_COLUMNS + ["col", "frame"])
    div = divisions(run.parent, run.birth_time, alive)
    drows = []
    for d in div.itertuples():
        k, m = d.last_frame, d.mother
        drows.append({"run": run.name, "substrate": run.substrate, "seed": run.seed, "time": d.time,
                      "mother": int(run.ids[m]), "daughter1": int(run.ids[d.daughter1]),
                      "daughter2": int(run.ids[d.daughter2]), "x": float(run.x[k, m]),
                      "y": float(run.y[k, m]), "mother_border": int(run.border[k, m]),
                      "mother_col": int(m), "frame": int(k)})
    return onsets, pd.DataFrame(drows, columns=DIVISION_COLUMNS + ["mother_col", "frame"])
