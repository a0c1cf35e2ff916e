"""Leader onsets and divisions of a run, and the fields around them in the event's frame
(docs/events.md).

* array functions on the (time, cell) arrays of a run: ``leader_onsets``, ``origins``,
  ``tortuosity``, ``divisions``, ``tracked``, ``event_frame``, ``sample_bins``,
  ``bootstrap_difference``;
* ``RunArrays`` / ``run_arrays(ds)``: the plain arrays of one run file (docs/netcdf.md);
* ``analyse_run(run, cfg)`` finds the events of one run and samples their fields and those of their
  controls; ``combine(results, cfg)`` turns the runs of an experiment into the output tables and
  maps (``leader_onsets``, ``divisions``, ``maps``, ``events``).

Frames must be evenly spaced (``record: full``). Lags are whole frames: lag L min of an event at
frame k is frame k + round(L / spacing). Units: um, h; lags in minutes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
import xarray as xr

from ..geometry import outward_normals
from .fields import piv_frames, run_params, sheet_fields
from .observables import frame_times

EVENTS = ("onset", "division")
GROUPS = ("event", "control")
MAP_FIELDS = ("order", "divergence", "vorticity", "density_rel", "vx", "vy")
# the per-sample numbers of results/figures/events.csv, per event type (docs/events.md)
QUANTITIES = {"onset": ("order_100um", "order_edge", "order_interior", "density_behind"),
              "division": ("divergence_site", "divergence_ring")}
_SAMPLED = ("order", "divergence", "vorticity", "density_rel", "vx", "vy", "border_distance")
EVENT_KEYS = ("leader_min_duration", "origin_lag", "map_radius", "map_grid", "onset_lags_min",
              "division_lags_min", "controls_per_event", "onset_control_window",
              "division_control_window", "edge_width", "site_radius", "bootstrap", "seed")


# --------------------------------------------------------------------------------------------------
# Configuration
# --------------------------------------------------------------------------------------------------

def event_config(analysis: dict) -> dict:
    """The ``analysis`` config block's ``events`` keys and ``piv_interval``, ``piv_grid``, typed and
    checked. Raises ValueError naming the key, what was expected and what was given."""
    ev = analysis.get("events")
    if not isinstance(ev, dict):
        raise ValueError(f"analysis.events: expected a mapping with keys {list(EVENT_KEYS)}, got {ev!r}")
    missing = [k for k in EVENT_KEYS if k not in ev]
    if missing:
        raise ValueError(f"analysis.events: missing key(s) {missing}")
    out = {}
    for key in ("leader_min_duration", "origin_lag", "map_radius", "map_grid", "onset_control_window",
                "division_control_window", "edge_width", "site_radius"):
        v = ev[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not v > 0:
            raise ValueError(f"analysis.events.{key}: expected a number > 0, got {v!r}")
        out[key] = float(v)
    for key in ("controls_per_event", "bootstrap"):
        v = ev[key]
        if isinstance(v, bool) or not isinstance(v, int) or v < 1:
            raise ValueError(f"analysis.events.{key}: expected an integer >= 1, got {v!r}")
        out[key] = int(v)
    if isinstance(ev["seed"], bool) or not isinstance(ev["seed"], int) or ev["seed"] < 0:
        raise ValueError(f"analysis.events.seed: expected an integer >= 0, got {ev['seed']!r}")
    out["seed"] = int(ev["seed"])
    for key in ("onset_lags_min", "division_lags_min"):
        v = ev[key]
        if (not isinstance(v, list) or not v
                or any(isinstance(x, bool) or not isinstance(x, (int, float)) for x in v)
                or len(set(v)) != len(v)):
            raise ValueError(f"analysis.events.{key}: expected a non-empty list of distinct numbers "
                             f"(minutes), got {v!r}")
        out[key] = [float(x) for x in v]
    out["piv_interval"], out["piv_grid"] = float(analysis["piv_interval"]), float(analysis["piv_grid"])
    return out


def lag_axis(cfg: dict) -> np.ndarray:
    """The union of the onset and division lags (min), sorted: the ``lag`` coordinate of the maps."""
    return np.array(sorted(set(cfg["onset_lags_min"]) | set(cfg["division_lags_min"])))


def map_axis(cfg: dict) -> np.ndarray:
    """u and v coordinates of the maps (um): -map_radius .. map_radius in steps of map_grid."""
    n = int(np.floor(cfg["map_radius"] / cfg["map_grid"] + 1e-9))
    return np.arange(-n, n + 1) * cfg["map_grid"]


# --------------------------------------------------------------------------------------------------
# Plain arrays of one run
# --------------------------------------------------------------------------------------------------

@dataclass
class RunArrays:
    """The (T, N) arrays of one run: T frames (``times`` (T,) h, evenly spaced ``spacing`` h) and
    N cells (``ids`` (N,), ``parent`` (N,) column index of the mother or -1, ``birth_time`` (N,) h).
    ``x``, ``y`` um (NaN where not alive), ``border``, ``leader``, ``detached`` bool, ``border_rank``
    int (-1 off the loop). ``rho0`` (1/um^2), ``r_cut`` (um) from the run's parameters."""
    name: str
    substrate: str
    seed: int
    times: np.ndarray
    spacing: float
    ids: np.ndarray
    parent: np.ndarray
    birth_time: np.ndarray
    x: np.ndarray
    y: np.ndarray
    border: np.ndarray
    border_rank: np.ndarray
    leader: np.ndarray
    detached: np.ndarray
    rho0: float
    r_cut: float

    @property
    def alive(self) -> np.ndarray:
        return np.isfinite(self.x) & np.isfinite(self.y)

    def frame(self, k: int) -> dict:
        """Frame ``k`` as ``observables.frame`` returns it (alive cells only), plus ``cols`` (M,),
        the column index of each alive cell."""
        cols = np.flatnonzero(np.isfinite(self.x[k]) & np.isfinite(self.y[k]))
        return {"time": float(self.times[k]), "cols": cols, "ids": self.ids[cols],
                "xy": np.column_stack([self.x[k, cols], self.y[k, cols]]),
                "border": self.border[k, cols], "border_rank": self.border_rank[k, cols],
                "detached": self.detached[k, cols]}


def even_spacing(times: np.ndarray) -> float:
    """The frame spacing (h) of evenly spaced ``times`` (T,); ValueError otherwise."""
    if times.size < 2:
        raise ValueError(f"event analysis needs at least 2 frames, got {times.size}")
    d = np.diff(times)
    if not np.allclose(d, d[0], rtol=1e-6, atol=1e-9) or not d[0] > 0:
        raise ValueError("event analysis needs evenly spaced frames (record: full); got spacings "
                         f"from {d.min():.6g} to {d.max():.6g} h")
    return float(d[0])


def run_arrays(ds, name: str = "") -> RunArrays:
    """The plain arrays of a run Dataset (docs/netcdf.md)."""
    need = ("x", "y", "border", "border_rank", "leader", "detached", "parent", "birth_time")
    missing = [v for v in need if v not in ds.variables]
    if missing:
        raise KeyError(f"{name or 'run'}: dataset lacks variable(s) {missing} (see docs/netcdf.md)")
    times = frame_times(ds)
    ids = np.asarray(ds["cell"].values).astype(np.int64)
    col_of = {int(c): i for i, c in enumerate(ids)}
    parent_id = np.asarray(ds["parent"].values).astype(np.int64)
    parent = np.array([col_of.get(int(p), -1) if p >= 0 else -1 for p in parent_id], dtype=np.int64)
    params = run_params(ds)

    def get(v, dtype):
        return np.asarray(ds[v].values).astype(dtype)

    return RunArrays(
        name=name, substrate=str(ds.attrs.get("substrate", "")), seed=int(ds.attrs.get("seed", -1)),
        times=times, spacing=even_spacing(times), ids=ids, parent=parent,
        birth_time=get("birth_time", np.float64), x=get("x", np.float64), y=get("y", np.float64),
        border=get("border", np.int64) != 0, border_rank=get("border_rank", np.int64),
        leader=get("leader", np.int64) != 0, detached=get("detached", np.int64) != 0,
        rho0=float(params["rho0"]), r_cut=float(params["r_cut"]))


# --------------------------------------------------------------------------------------------------
# Events
# --------------------------------------------------------------------------------------------------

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


# --------------------------------------------------------------------------------------------------
# The event frame
# --------------------------------------------------------------------------------------------------

def event_frame(centre, up, axis: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Lab positions of the event-frame map points.

    ``centre`` (2,) um, ``up`` (2,) the outward direction (normalised here), ``axis`` (n,) um the
    u and v coordinates. v runs along ``up``, u across it (u = v rotated by -90 degrees, so with
    up = +y, u = +x). Returns ``(points (n, n, 2) um indexed [v, u], e_u (2,), e_v (2,))``."""
    e_v = np.asarray(up, float) / np.hypot(*up)
    e_u = np.array([e_v[1], -e_v[0]])
    U, V = np.meshgrid(axis, axis)
    pts = np.asarray(centre, float) + U[..., None] * e_u + V[..., None] * e_v
    return pts, e_u, e_v


def sample_bins(field: np.ndarray, origin, grid: float, points: np.ndarray) -> np.ndarray:
    """Value of the bin of ``field`` (..., ny, nx) (side ``grid`` um, lower-left corner ``origin``)
    containing each of ``points`` (P..., 2) um; NaN outside the grid or for non-finite points.
    Returns shape (..., P...): the field's leading axes, then the points' shape."""
    field = np.asarray(field)
    ny, nx = field.shape[-2:]
    with np.errstate(invalid="ignore"):
        colf = np.floor((points[..., 0] - origin[0]) / grid)
        rowf = np.floor((points[..., 1] - origin[1]) / grid)
    inside = (rowf >= 0) & (rowf < ny) & (colf >= 0) & (colf < nx)
    row, col = np.where(inside, rowf, 0).astype(np.int64), np.where(inside, colf, 0).astype(np.int64)
    out = field[..., row, col].astype(np.float64)
    out[..., ~inside] = np.nan
    return out


def outward_directions(f: dict, centre) -> np.ndarray:
    """Outward unit direction (M, 2) of each alive cell of frame dict ``f``: the border loop's
    outward normal for a cell on the loop, r_hat from the sheet's ``centre`` for any other cell
    (a cell at the centre gets NaN)."""
    xy, rank = f["xy"], np.asarray(f["border_rank"])
    r = xy - np.asarray(centre, float)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = r / np.hypot(r[:, 0], r[:, 1])[:, None]
    on = np.flatnonzero(rank >= 0)
    if on.size >= 3:
        order = on[np.argsort(rank[on], kind="stable")]
        out[order] = outward_normals(xy[order])
    return out


# --------------------------------------------------------------------------------------------------
# One run
# --------------------------------------------------------------------------------------------------

def _quantities(maps: dict, axis: np.ndarray, cfg: dict) -> dict:
    """The per-sample numbers (docs/events.md) of maps (S, n, n) indexed [sample, v, u]."""
    U, V = np.meshgrid(axis, axis)
    r = np.hypot(U, V)
    disc = r <= cfg["map_radius"] + 1e-9
    edge = maps["border_distance"] <= cfg["edge_width"]

    def mean(values, mask):
        vals = np.where(mask & np.isfinite(values), values, 0.0)
        n = (mask & np.isfinite(values)).sum(axis=(1, 2))
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(n > 0, vals.sum(axis=(1, 2)) / n, np.nan)

    site = r <= cfg["site_radius"] + 1e-9
    return {"order_100um": mean(maps["order"], disc),
            "order_edge": mean(maps["order"], disc & edge),
            "order_interior": mean(maps["order"], disc & ~edge & np.isfinite(maps["border_distance"])),
            "density_behind": mean(maps["density_rel"], disc & (V < 0)),
            "divergence_site": mean(maps["divergence"], site),
            "divergence_ring": mean(maps["divergence"], disc & ~site)}


def _division_windows(run: RunArrays, children: dict) -> tuple[np.ndarray, np.ndarray]:
    """Per cell: the time it was born by division (NaN for seeded) and the time it divided (NaN)."""
    born = np.where(run.parent >= 0, run.birth_time, np.nan)
    divided = np.full(run.ids.size, np.nan)
    for m, kids in children.items():
        divided[m] = run.birth_time[kids[0]]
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


ONSET_COLUMNS = ["run", "substrate", "seed", "cell", "onset_time", "x", "y", "duration", "origin",
                 "path_length", "net_displacement", "tortuosity", "alive_start", "alive_end",
                 "origin_time"]
DIVISION_COLUMNS = ["run", "substrate", "seed", "time", "mother", "daughter1", "daughter2", "x", "y",
                    "mother_border"]


def _controls(run: RunArrays, onsets, divs, cfg, rng) -> list[tuple]:
    """(event type, event index, group, column, frame) of every sample: each event and
    ``controls_per_event`` controls drawn without replacement (fewer if fewer qualify)."""
    alive = run.alive
    children = _children(run.parent)
    born, divided = _division_windows(run, children)
    samples = []
    w_on = int(round(cfg["onset_control_window"] / run.spacing))
    lead_cum = np.concatenate([np.zeros((1, run.ids.size), int), np.cumsum(run.leader, axis=0)])
    T = run.times.size
    for e, (c, k) in enumerate(zip(onsets["col"], onsets["frame"])):
        samples.append(("onset", e, "event", int(c), int(k)))
        lo, hi = max(0, k - w_on), min(T, k + w_on + 1)
        never = (lead_cum[hi] - lead_cum[lo]) == 0
        pool = np.flatnonzero(run.border[k] & alive[k] & never)
        for c2 in rng.permutation(pool)[:cfg["controls_per_event"]]:
            samples.append(("onset", e, "control", int(c2), int(k)))
    w_div = cfg["division_control_window"]
    for e, (m, k) in enumerate(zip(divs["mother_col"], divs["frame"])):
        samples.append(("division", e, "event", int(m), int(k)))
        t = run.times[k]
        near = (np.abs(born - t) <= w_div) | (np.abs(divided - t) <= w_div)
        pool = np.flatnonzero(alive[k] & ~near)
        for c2 in rng.permutation(pool)[:cfg["controls_per_event"]]:
            samples.append(("division", e, "control", int(c2), int(k)))
    return samples


def _children(parent: np.ndarray) -> dict:
    out: dict = {}
    for c in np.flatnonzero(parent >= 0):
        out.setdefault(int(parent[c]), []).append(int(c))
    return out


def _lag_frames(lags_min, spacing: float) -> np.ndarray:
    return np.array([int(round(lag / 60.0 / spacing)) for lag in lags_min], dtype=int)


SELECT_FIELD = {"onset": "order", "division": "divergence"}  # picks the representative event


def analyse_run(run: RunArrays, cfg: dict, seed_offset: int = 0) -> dict:
    """Events of one run and the maps of every event and control sample at every lag.

    Each event and each of its controls is a sample, taken at every lag of its event type whose
    frame lies in the record. Fields are computed only at the frames some sample needs
    (``sheet_fields``), each map sampled in the event frame of the sample's tracked cells.
    Controls are drawn with ``numpy.random.default_rng([seed, seed_offset])``.

    Returns a dict: ``onsets``, ``divisions`` (DataFrames, see ``find_events``); ``samples``
    (DataFrame, one row per sample and lag: event, index, group, col, lag (min), frame, the
    ``QUANTITIES`` numbers); ``sums``, ``counts``: field -> (2, L, 2, n, n) sum and number of the
    finite map values per (event type, lag of ``lag_axis``, group, v, u); ``select``: event type ->
    (S_e, n, n) float32 maps of ``SELECT_FIELD`` of the event-group rows of ``samples`` (in order).
    """
    onsets, divs = find_events(run, cfg)
    rng = np.random.default_rng([cfg["seed"], seed_offset])
    base = _controls(run, onsets, divs, cfg, rng)
    lags = {"onset": cfg["onset_lags_min"], "division": cfg["division_lags_min"]}
    shifts = {ev: _lag_frames(lags[ev], run.spacing) for ev in EVENTS}
    T = run.times.size
    rows = []
    for ev, e, group, c, k in base:
        for lag, sh in zip(lags[ev], shifts[ev]):
            if 0 <= k + sh < T:
                rows.append((ev, e, group, c, lag, k + sh))
    samples = pd.DataFrame(rows, columns=["event", "index", "group", "col", "lag", "frame"])
    maps = sample_maps(run, samples, cfg)
    for name, values in _quantities(maps, map_axis(cfg), cfg).items():
        samples[name] = values
    lag_ax, n = lag_axis(cfg), map_axis(cfg).size
    shape = (len(EVENTS), lag_ax.size, len(GROUPS), n, n)
    sums = {f: np.zeros(shape) for f in MAP_FIELDS}
    counts = {f: np.zeros(shape, dtype=np.int64) for f in MAP_FIELDS}
    for (ev, lag, group), idx in samples.groupby(["event", "lag", "group"]).indices.items():
        key = (EVENTS.index(ev), int(np.searchsorted(lag_ax, lag)), GROUPS.index(group))
        for f in MAP_FIELDS:
            m = maps[f][idx]
            sums[f][key] = np.nansum(m, axis=0, dtype=np.float64)
            counts[f][key] = np.isfinite(m).sum(axis=0)
    select = {ev: maps[SELECT_FIELD[ev]][((samples["event"] == ev) & (samples["group"] == "event")).to_numpy()]
              for ev in EVENTS}
    return {"name": run.name, "substrate": run.substrate, "seed": run.seed, "onsets": onsets,
            "divisions": divs, "samples": samples, "sums": sums, "counts": counts, "select": select}


def sample_maps(run: RunArrays, samples: pd.DataFrame, cfg: dict) -> dict:
    """Maps (S, n, n) float32 indexed [sample, v, u] of every field of ``_SAMPLED`` for the rows
    of ``samples`` (columns ``event``, ``col``: the cell column, ``frame``): centred on the mean
    position of the cell's ``tracked`` cells, v along their mean outward direction
    (``outward_directions``), values of the bins (``piv_grid``) containing the map points, NaN
    beyond ``map_radius``. The velocity maps ``vx``, ``vy`` are the components along u and along v
    (um/h). ``border_distance`` is computed only at frames with an onset sample."""
    axis = map_axis(cfg)
    n = axis.size
    maps = np.full((len(_SAMPLED), len(samples), n, n), np.nan, dtype=np.float32)
    if len(samples):
        alive, children = run.alive, _children(run.parent)
        U, V = np.meshgrid(axis, axis)
        outside = np.hypot(U, V) > cfg["map_radius"] + 1e-9
        cols, onset = samples["col"].to_numpy(int), (samples["event"] == "onset").to_numpy()
        iu, iv = _SAMPLED.index("vx"), _SAMPLED.index("vy")
        for k, idx in samples.groupby("frame").indices.items():
            fields, f, out_dir = _frame_fields(run, int(k), cfg, bool(onset[idx].any()))
            pos = np.full(run.ids.size, -1)
            pos[f["cols"]] = np.arange(f["cols"].size)
            centre, up = np.full((idx.size, 2), np.nan), np.full((idx.size, 2), np.nan)
            for r, i in enumerate(idx):
                cells = pos[tracked(cols[i], int(k), alive, run.parent, children)]
                if cells.size:
                    centre[r], up[r] = f["xy"][cells].mean(axis=0), out_dir[cells].mean(axis=0)
            with np.errstate(invalid="ignore", divide="ignore"):
                e_v = up / np.hypot(up[:, 0], up[:, 1])[:, None]
            e_u = np.column_stack([e_v[:, 1], -e_v[:, 0]])
            pts = (centre[:, None, None, :] + U[None, ..., None] * e_u[:, None, None, :]
                   + V[None, ..., None] * e_v[:, None, None, :])           # (R, n, n, 2)
            stack = np.stack([fields[name] for name in _SAMPLED])       # (F, ny, nx)
            got = sample_bins(stack, fields["origin"], cfg["piv_grid"], pts)  # (F, R, n, n)
            vx, vy = got[iu].copy(), got[iv]
            got[iu] = vx * e_u[:, 0, None, None] + vy * e_u[:, 1, None, None]
            got[iv] = vx * e_v[:, 0, None, None] + vy * e_v[:, 1, None, None]
            got[:, :, outside] = np.nan
            maps[:, idx] = got
    return dict(zip(_SAMPLED, maps))


def _frame_fields(run: RunArrays, k: int, cfg: dict, border_distance: bool = True):
    i0, i1 = piv_frames(run.times, float(run.times[k]), cfg["piv_interval"])
    f0, f1 = run.frame(i0), run.frame(i1)
    f = run.frame(k)
    fields = sheet_fields(f0, f1, f, cfg["piv_grid"], run.rho0, run.r_cut, border_distance)
    return fields, f, outward_directions(f, fields["centre"])


# --------------------------------------------------------------------------------------------------
# All runs of an experiment
# --------------------------------------------------------------------------------------------------

def run_weights(n_runs: int, n_boot: int, rng) -> np.ndarray:
    """(n_boot, n_runs) multiplicities of ``n_runs`` runs drawn with replacement, ``n_boot`` times."""
    if n_runs == 0:
        return np.zeros((n_boot, 0))
    return rng.multinomial(n_runs, np.full(n_runs, 1.0 / n_runs), size=n_boot).astype(np.float64)


def bootstrap_difference(event_sum, event_n, control_sum, control_n, weights) -> dict:
    """Event mean, control mean, their difference and its 95 % bootstrap interval over runs.

    ``event_sum``, ``event_n``, ``control_sum``, ``control_n`` (R,): per run, the sum and number of
    the finite sample values; ``weights`` (B, R): run multiplicities of B resamples of the runs
    (``run_weights``). Means pool the samples of the (resampled) runs. The interval is the 2.5 and
    97.5 percentiles of the resampled differences (resamples with an empty group left out); NaN
    when a group has no sample."""
    es, en, cs, cn = (np.asarray(a, float) for a in (event_sum, event_n, control_sum, control_n))
    with np.errstate(invalid="ignore", divide="ignore"):
        e_mean = es.sum() / en.sum() if en.sum() else np.nan
        c_mean = cs.sum() / cn.sum() if cn.sum() else np.nan
        diff = (weights @ es) / (weights @ en) - (weights @ cs) / (weights @ cn)
    diff = diff[np.isfinite(diff)]
    lo, hi = np.percentile(diff, [2.5, 97.5]) if diff.size else (np.nan, np.nan)
    return {"event_mean": float(e_mean), "control_mean": float(c_mean),
            "difference": float(e_mean - c_mean), "ci_low": float(lo), "ci_high": float(hi)}


def _example(results: list, cfg: dict, ev: str, mean_map: np.ndarray, lags: list):
    """(run index, event index) of the representative event of type ``ev`` among ``results``
    (one substrate): of the events with a sample at the most lags, the one whose
    ``SELECT_FIELD`` maps, over those lags, have the smallest mean squared difference from the
    average event maps ``mean_map`` (L_ev, n, n) (pixels finite in both); ties to the first run,
    then the first event. None if there is no event."""
    best, best_key = None, None
    for r, res in enumerate(results):
        s = res["samples"]
        rows = s[(s["event"] == ev) & (s["group"] == "event")].reset_index(drop=True)
        maps = res["select"][ev]
        for e, idx in rows.groupby("index").indices.items():
            lag_i = [lags.index(float(lag)) for lag in rows["lag"].to_numpy()[idx]]
            d = maps[idx] - mean_map[lag_i]
            ok = np.isfinite(d)
            msd = float((d[ok] ** 2).mean()) if ok.any() else np.inf
            key = (-len(idx), msd, r, int(e))
            if best_key is None or key < best_key:
                best, best_key = (r, int(e)), key
    return best


def combine(results: list, cfg: dict, load) -> dict:
    """The experiment's output tables and maps from ``analyse_run`` of each of its runs.

    ``load(name) -> RunArrays`` re-reads a run (the representative events' maps are sampled again,
    all fields at every lag). Returns a dict: ``leader_onsets``, ``divisions`` (DataFrames, the
    columns of ``ONSET_COLUMNS`` and ``DIVISION_COLUMNS``), ``maps`` (xarray.Dataset, docs/events.md)
    and ``events`` (DataFrame, the rows of results/figures/events.csv).
    """
    onsets = pd.concat([r["onsets"] for r in results], ignore_index=True)[ONSET_COLUMNS] \
        if results else pd.DataFrame(columns=ONSET_COLUMNS)
    divs = pd.concat([r["divisions"] for r in results], ignore_index=True)[DIVISION_COLUMNS] \
        if results else pd.DataFrame(columns=DIVISION_COLUMNS)
    substrates = list(dict.fromkeys(r["substrate"] for r in results))
    lag_ax, axis = lag_axis(cfg), map_axis(cfg)
    n, L = axis.size, lag_ax.size
    lags = {"onset": cfg["onset_lags_min"], "division": cfg["division_lags_min"]}
    dims = ("event", "substrate", "lag", "group", "v", "u")
    mean = {f: np.full((2, len(substrates), L, 2, n, n), np.nan) for f in MAP_FIELDS}
    n_events = np.zeros((2, len(substrates), L, 2), dtype=np.int64)
    n_runs = np.zeros_like(n_events)
    example = {f: np.full((2, len(substrates), L, n, n), np.nan) for f in MAP_FIELDS}
    ex_run = np.full((2, len(substrates)), "", dtype=object)
    ex_cell = np.full((2, len(substrates)), -1, dtype=np.int64)
    ex_time = np.full((2, len(substrates)), np.nan)
    rows = []
    rng = np.random.default_rng([cfg["seed"], 1])
    for si, sub in enumerate(substrates):
        res = [r for r in results if r["substrate"] == sub]
        for f in MAP_FIELDS:
            tot = sum(r["sums"][f] for r in res)
            cnt = sum(r["counts"][f] for r in res)
            with np.errstate(invalid="ignore", divide="ignore"):
                mean[f][:, si] = np.where(cnt > 0, tot / np.maximum(cnt, 1), np.nan)
        allsamples = pd.concat([r["samples"].assign(_run=i) for i, r in enumerate(res)], ignore_index=True)
        for (ev, lag, group), g in allsamples.groupby(["event", "lag", "group"]):
            key = (EVENTS.index(ev), si, int(np.searchsorted(lag_ax, lag)), GROUPS.index(group))
            n_events[key], n_runs[key] = len(g), g["_run"].nunique()
        weights = run_weights(len(res), cfg["bootstrap"], rng)
        for ei, ev in enumerate(EVENTS):
            li = [int(np.searchsorted(lag_ax, lag)) for lag in lags[ev]]
            pick = _example(res, cfg, ev, mean[SELECT_FIELD[ev]][ei, si, li, 0], lags[ev])
            if pick is not None:
                r, e = pick
                table = res[r]["onsets" if ev == "onset" else "divisions"].iloc[e]
                ex_run[ei, si] = res[r]["name"]
                ex_cell[ei, si] = int(table["cell"] if ev == "onset" else table["mother"])
                ex_time[ei, si] = float(table["onset_time"] if ev == "onset" else table["time"])
                s = res[r]["samples"]
                mine = s[(s["event"] == ev) & (s["group"] == "event") & (s["index"] == e)]
                got = sample_maps(load(res[r]["name"]), mine, cfg)
                for f in MAP_FIELDS:
                    for j, lag in enumerate(mine["lag"]):
                        example[f][ei, si, int(np.searchsorted(lag_ax, lag))] = got[f][j]
            sel = allsamples[allsamples["event"] == ev]
            for lag in lags[ev]:
                at = sel[sel["lag"] == lag]
                for q in QUANTITIES[ev]:
                    per = {}
                    for group in GROUPS:
                        g = at[(at["group"] == group) & np.isfinite(at[q])]
                        per[group] = (np.bincount(g["_run"], weights=g[q], minlength=len(res)),
                                      np.bincount(g["_run"], minlength=len(res)), g)
                    stats = bootstrap_difference(per["event"][0], per["event"][1], per["control"][0],
                                                 per["control"][1], weights)
                    rows.append({"substrate": sub, "event": ev, "lag_min": lag, "quantity": q, **stats,
                                 "n_events": len(per["event"][2]),
                                 "n_runs": int(per["event"][2]["_run"].nunique())})
    coords = {"event": list(EVENTS), "substrate": substrates, "lag": lag_ax, "group": list(GROUPS),
              "v": axis, "u": axis}
    data = {f: (dims, mean[f].astype(np.float32), {"units": _UNITS[f]}) for f in MAP_FIELDS}
    data["n_events"] = (dims[:4], n_events, {"units": "1", "long_name": "samples averaged"})
    data["n_runs"] = (dims[:4], n_runs, {"units": "1", "long_name": "runs with a sample"})
    for f in MAP_FIELDS:
        data[f"example_{f}"] = (("event", "substrate", "lag", "v", "u"), example[f].astype(np.float32),
                                {"units": _UNITS[f]})
    data["example_run"] = (("event", "substrate"), ex_run.astype(str))
    data["example_cell"] = (("event", "substrate"), ex_cell)
    data["example_time"] = (("event", "substrate"), ex_time, {"units": "h"})
    maps = xr.Dataset(data, coords=coords, attrs={
        "description": "event-frame maps around leader onsets and divisions (docs/events.md)",
        "map_radius_um": cfg["map_radius"], "map_grid_um": cfg["map_grid"],
        "piv_interval_h": cfg["piv_interval"], "piv_grid_um": cfg["piv_grid"]})
    maps["lag"].attrs["units"] = "min"
    maps["u"].attrs.update(units="um", long_name="across the outward direction")
    maps["v"].attrs.update(units="um", long_name="along the outward direction (up)")
    for ei, ev in enumerate(EVENTS):  # lags that do not apply to an event type
        off = ~np.isin(lag_ax, lags[ev])
        for f in MAP_FIELDS:
            maps[f].values[ei, :, off] = np.nan
    return {"leader_onsets": onsets, "divisions": divs, "maps": maps,
            "events": pd.DataFrame(rows, columns=EVENT_TABLE_COLUMNS)}


EVENT_TABLE_COLUMNS = ["substrate", "event", "lag_min", "quantity", "event_mean", "control_mean",
                       "difference", "ci_low", "ci_high", "n_events", "n_runs"]
_UNITS = {"order": "1", "divergence": "1/h", "vorticity": "1/h", "density_rel": "1", "vx": "um/h",
          "vy": "um/h"}


def _analyse_file(job) -> dict:
    from ..io import read_dataset

    path, name, cfg, offset = job
    try:
        return analyse_run(run_arrays(read_dataset(path), name), cfg, offset)
    except Exception as err:
        raise RuntimeError(f"{path}: event analysis failed: {err}") from err


def analyse_files(paths: list, names: list, cfg: dict, processes: int = 1) -> dict:
    """``combine`` of ``analyse_run`` over the run files ``paths`` named ``names`` (run i draws its
    controls with seed_offset i), on ``processes`` worker processes. The result is the same for
    any ``processes``."""
    from ..io import read_dataset

    if len(paths) != len(names):
        raise ValueError(f"{len(paths)} run files but {len(names)} names")
    jobs = [(str(p), n, cfg, i) for i, (p, n) in enumerate(zip(paths, names))]
    if processes > 1 and len(jobs) > 1:
        import multiprocessing as mp

        with mp.get_context("fork").Pool(min(processes, len(jobs))) as pool:
            results = pool.map(_analyse_file, jobs, chunksize=1)
    else:
        results = [_analyse_file(j) for j in jobs]
    where = dict(zip(names, paths))
    return combine(results, cfg, lambda name: run_arrays(read_dataset(where[name]), name))
