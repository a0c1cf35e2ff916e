"""Seeding per Table 1 (docs/model.md section 6): a disc of the substrate's diameter and cell
count."""

from __future__ import annotations

import numpy as np

from ..config.params import Params
from .forces import interaction_force
from .neighbours import find_neighbours, sector_frame_angles
from .state import State


def hexagonal_spacing(n_cells: int, diameter: float) -> float:
    """Spacing (um) of a hexagonal lattice with n_cells in a disc of `diameter`."""
    rho = n_cells / (np.pi * diameter ** 2 / 4.0)
    return float(np.sqrt(2.0 / (np.sqrt(3.0) * rho)))


def random_disc_points(n: int, radius: float, d_min: float, rng: np.random.Generator,
                       max_rounds: int = 2000) -> np.ndarray:
    """Random sequential adsorption: n points in a disc with pairwise distance >= d_min (um).

    Vectorized in rounds: each round draws a batch of candidates, drops those within d_min of an
    accepted point (KD-tree query) and, of two candidates closer than d_min, the later one; the
    survivors are accepted in draw order up to n. Raises ValueError when the disc cannot be
    filled (near the RSA jamming coverage of 0.547).
    """
    from scipy.spatial import cKDTree

    pts = np.empty((0, 2))
    for _ in range(max_rounds):
        need = n - len(pts)
        if need <= 0:
            break
        m = max(1024, 2 * need)
        r = radius * np.sqrt(rng.random(m))
        phi = rng.uniform(0.0, 2.0 * np.pi, m)
        cand = np.stack([r * np.cos(phi), r * np.sin(phi)], axis=1)
        if len(pts):
            dist, _ = cKDTree(pts).query(cand, distance_upper_bound=d_min)
            cand = cand[~(dist < d_min)]
        clash = cKDTree(cand).query_pairs(d_min, output_type="ndarray")
        drop = np.zeros(len(cand), dtype=bool)
        drop[clash.max(axis=1)] = True if len(clash) else False
        pts = np.concatenate([pts, cand[~drop][:need]])
    if len(pts) < n:
        raise ValueError(f"seeding: could not place {n} cells at minimum distance {d_min:.2f} um "
                         f"in a disc of radius {radius:.1f} um (placed {len(pts)}); lower "
                         f"seed_min_distance")
    return pts


def seed_monolayer(p: Params, rng: np.random.Generator) -> State:
    """Cells at t = 0: RSA in the Table 1 disc, optional relaxation, v = 0, eta stationary.

    Under sector_frame random each cell's sector angle is drawn uniform in [0, 2 pi) from `rng`
    after the noise (the other frames draw nothing, so their seeding is unchanged).
    """
    n = p.n_cells
    d_min = p.seed_min_distance * hexagonal_spacing(n, p.diameter)
    x = random_disc_points(n, 0.5 * p.diameter, d_min, rng)
    eta = rng.standard_normal((n, 2)) * np.sqrt(1.0 / (2.0 * p.tau))
    angle = rng.uniform(0.0, 2.0 * np.pi, n) if p.sector_frame == "random" else None
    frame = sector_frame_angles(p, np.zeros((n, 2)), angle)
    steps = int(round(p.seed_relax_time / p.dt))
    for _ in range(steps):  # overdamped relaxation under F_int and friction only
        nb, _ = find_neighbours(x, p, frame=frame)
        x = x + p.dt * interaction_force(x, nb, p) / p.alpha
    return State(x=x, v=np.zeros((n, 2)), eta=eta, ids=np.arange(n, dtype=np.int64),
                 parent=np.full(n, -1, dtype=np.int64), birth=np.zeros(n), t=0.0, next_id=n,
                 sector_angle=angle)
