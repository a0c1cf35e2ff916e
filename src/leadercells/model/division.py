"""Density-dependent division (Eq 7, docs/model.md section 5)."""

from __future__ import annotations

import numpy as np

from ..config.params import Params
from .state import State


def division_time(rho: np.ndarray, p: Params) -> np.ndarray:
    """Eq 7: T(rho) = T0 (1 + (rho/rho0)^4), h."""
    return p.T0 * (1.0 + (rho / p.rho0) ** 4)


def dividing_cells(rho: np.ndarray, dt: float, p: Params, rng: np.random.Generator) -> np.ndarray:
    """Indices of cells that divide in this step: probability dt / T(rho_i) each (Poisson clock)."""
    return np.flatnonzero(rng.random(len(rho)) < dt / division_time(rho, p))


def divide(state: State, mothers: np.ndarray, p: Params, rng: np.random.Generator) -> State:
    """Replace each mother by two daughters at x +- (l/2) e, e a random unit vector.

    Daughter A takes the mother's index (so index-based caches such as the border loop stay
    valid), daughter B is appended. Both inherit v and eta, get new ids, parent = mother id and
    birth time = state.t. Where the state carries sector angles (sector_frame random), both
    daughters draw new ones, uniform in [0, 2 pi), after the division directions.
    """
    k = len(mothers)
    if k == 0:
        return state
    phi = rng.uniform(0.0, 2.0 * np.pi, k)
    off = 0.5 * p.division_distance * np.stack([np.cos(phi), np.sin(phi)], axis=1)
    ids_a = state.next_id + np.arange(k)
    ids_b = state.next_id + k + np.arange(k)
    x = state.x.copy()
    x_b = x[mothers] - off
    x[mothers] = x[mothers] + off
    parent = state.parent.copy()
    mother_ids = state.ids[mothers]
    parent[mothers] = mother_ids
    ids = state.ids.copy()
    ids[mothers] = ids_a
    birth = state.birth.copy()
    birth[mothers] = state.t
    angle = None
    if state.sector_angle is not None:
        new = rng.uniform(0.0, 2.0 * np.pi, 2 * k)
        angle = state.sector_angle.copy()
        angle[mothers] = new[:k]
        angle = np.concatenate([angle, new[k:]])
    return State(
        x=np.concatenate([x, x_b]),
        v=np.concatenate([state.v, state.v[mothers]]),
        eta=np.concatenate([state.eta, state.eta[mothers]]),
        ids=np.concatenate([ids, ids_b]),
        parent=np.concatenate([parent, mother_ids]),
        birth=np.concatenate([birth, np.full(k, state.t)]),
        t=state.t,
        next_id=state.next_id + 2 * k,
        sector_angle=angle,
    )
