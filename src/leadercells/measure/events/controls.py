"""Controls of each event: drawn at random from the cells that qualify, or matched to the event on
its confounders (docs/events.md, "Controls").

* an onset's future leader already sits on a convex bump of the border two hours before, farther
  from the centre than most border cells: its matched controls are the qualifying border cells
  nearest to it in (curvature H, distance from the sheet's centre) at the matching frame, the
  frame of the earliest onset lag (an interior-origin cell is matched on the distance alone,
  among interior cells);
* a dividing cell is less dense than most (Eq 7's clock runs faster where the density is low): its
  matched controls are the qualifying cells nearest to it in the model's density at its last frame.

Each run draws from its own random streams, keyed by the seed and the run's name
(``control_rng``), so a run's controls do not depend on which other runs are analysed.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ...model import streams
from .detect import children, division_windows, lineage_cell
from .runfile import RunArrays

#: spawn-key tag of the controls' streams (``leadercells.model.streams`` holds every tag)
STREAM_CONTROLS = streams.CONTROLS
#: the two control groups beside the events: drawn at random, matched on the confounders
CONTROL_GROUPS = ("control", "matched")
#: per-sample covariates at the matching frame (NaN where not defined)
COVARIATES = ("match_H", "match_radius", "match_density")


def control_rng(seed: int, run_name: str, group: str) -> np.random.Generator:
    """The generator of one run's ``group`` controls: ``SeedSequence(seed, spawn_key=(1, crc32 of
    the run name, group index))``, a stream of its own for every run and group."""
    return streams.tagged_rng(seed, STREAM_CONTROLS, streams.name_number(run_name),
                              CONTROL_GROUPS.index(group))


def nearest(target, pool_values, n: int, rng: np.random.Generator) -> np.ndarray:
    """Indices (<= n) of the rows of ``pool_values`` (P, k) nearest to ``target`` (k,): Euclidean
    distance after dividing each column by its sd over the pool (1 if the sd is 0 or undefined);
    rows with a non-finite value are skipped; ties go to a random order (``rng``)."""
    pool_values = np.asarray(pool_values, float).reshape(len(pool_values), -1)
    target = np.asarray(target, float).reshape(-1)
    order = rng.permutation(len(pool_values))
    vals = pool_values[order]
    ok = np.isfinite(vals).all(axis=1)
    if not ok.any() or not np.isfinite(target).all():
        return np.empty(0, dtype=np.int64)
    scale = vals[ok].std(axis=0)
    scale[~(scale > 0)] = 1.0
    d = np.sqrt((((vals - target) / scale) ** 2).sum(axis=1))
    d[~ok] = np.inf
    pick = np.argsort(d, kind="stable")[:n]
    return order[pick[np.isfinite(d[pick])]]


def sheet_centre(run: RunArrays, k: int) -> np.ndarray:
    """(2,) um: the centroid of the alive, attached cells of frame k (all alive cells if none)."""
    alive = run.alive[k]
    use = alive & ~run.detached[k]
    use = use if use.any() else alive
    return np.array([run.x[k, use].mean(), run.y[k, use].mean()])


def _radius(run: RunArrays, k: int) -> np.ndarray:
    c = sheet_centre(run, k)
    return np.hypot(run.x[k] - c[0], run.y[k] - c[1])


def _shift(lag_min: float, spacing: float) -> int:
    return int(round(lag_min / 60.0 / spacing))


def controls(run: RunArrays, onsets: pd.DataFrame, divs: pd.DataFrame, cfg: dict) -> pd.DataFrame:
    """Every base sample of a run: each event and its controls, one row each.

    Columns: ``event`` (onset | division), ``index`` (row of ``onsets`` / ``divs``), ``group``
    (event | control | matched), ``col`` (cell column), ``frame`` (the event frame, from which the
    lags count), ``match_frame``, and ``COVARIATES`` at the matching frame. ``control``: up to
    ``controls_per_event`` cells drawn without replacement from those that qualify; ``matched``:
    the as many qualifying cells nearest to the event on its confounders (module docstring).

    Qualifying, onsets: border cells (at the onset frame for ``control``, at the matching frame
    for ``matched``) not flagged leader at any frame within ``onset_control_window`` either way of
    the onset; divisions: cells alive at the event frame that neither divide nor are born within
    ``division_control_window`` either way.
    """
    alive = run.alive
    kids = children(run.parent)
    born, divided = division_windows(run, kids)
    rngs = {g: control_rng(cfg["seed"], run.name, g) for g in CONTROL_GROUPS}
    n_ctrl = cfg["controls_per_event"]
    rows = []
    T = run.times.size
    w_on = int(round(cfg["onset_control_window"] / run.spacing))
    lead_cum = np.concatenate([np.zeros((1, run.ids.size), int), np.cumsum(run.leader, axis=0)])
    ref_shift = _shift(min(cfg["onset_lags_min"]), run.spacing)
    radius = {}

    def covariates(k, cols):
        if k not in radius:
            radius[k] = _radius(run, k)
        cols = np.asarray(cols, dtype=np.int64)
        return np.column_stack([run.H[k, cols], radius[k][cols], run.density[k, cols]])

    def add(ev, e, group, cols, k, k_match):
        cov = covariates(k_match, cols)
        for c, v in zip(cols, cov):
            rows.append((ev, e, group, int(c), int(k), int(k_match), *v))

    for e, (c, k) in enumerate(zip(onsets["col"], onsets["frame"])):
        k, c = int(k), int(c)
        k_ref = max(k + ref_shift, 0)
        lo, hi = max(0, k - w_on), min(T, k + w_on + 1)
        never = (lead_cum[hi] - lead_cum[lo]) == 0
        add("onset", e, "event", [c], k, k_ref)
        pool = np.flatnonzero(run.border[k] & alive[k] & never)
        add("onset", e, "control", rngs["control"].permutation(pool)[:n_ctrl], k, k_ref)
        a = lineage_cell(c, k_ref, alive, run.parent)        # the future leader at k_ref
        if a < 0:
            continue
        radius.setdefault(k_ref, _radius(run, k_ref))
        if run.border[k_ref, a]:
            pool = np.flatnonzero(run.border[k_ref] & alive[k_ref] & never)
            values = np.column_stack([run.H[k_ref, pool], radius[k_ref][pool]])
            target = [run.H[k_ref, a], radius[k_ref][a]]
        else:
            pool = np.flatnonzero(~run.border[k_ref] & alive[k_ref] & ~run.detached[k_ref] & never)
            values, target = radius[k_ref][pool], [radius[k_ref][a]]
        pool_keep = pool != a
        pick = nearest(target, np.asarray(values).reshape(len(pool), -1)[pool_keep], n_ctrl,
                       rngs["matched"])
        add("onset", e, "matched", pool[pool_keep][pick], k, k_ref)

    w_div = cfg["division_control_window"]
    for e, (m, k) in enumerate(zip(divs["mother_col"], divs["frame"])):
        k, m = int(k), int(m)
        add("division", e, "event", [m], k, k)
        t = run.times[k]
        near = (np.abs(born - t) <= w_div) | (np.abs(divided - t) <= w_div)
        pool = np.flatnonzero(alive[k] & ~near)
        add("division", e, "control", rngs["control"].permutation(pool)[:n_ctrl], k, k)
        pick = nearest([run.density[k, m]], run.density[k, pool], n_ctrl, rngs["matched"])
        add("division", e, "matched", pool[pick], k, k)
    return pd.DataFrame(rows, columns=["event", "index", "group", "col", "frame", "match_frame",
                                       *COVARIATES])
