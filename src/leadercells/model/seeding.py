"""Seeding per Table 1 (MODEL.md section 6): a disc of the substrate's diameter and cell count."""

from __future__ import annotations

import numpy as np

from ..params import Params
from ..state import State
from .forces import interaction_force
from .neighbours import find_neighbours


def hexagonal_spacing(n_cells: int, diameter: float) -> float:
    """Spacing (um) of a hexagonal lattice with n_cells in a disc of `diameter`."""
    rho = n_cells / (np.pi * diameter ** 2 / 4.0)
    return float(np.sqrt(2.0 / (np.sqrt(3.0) * rho)))


def random_disc_points(n: int, radius: float, d_min: float, rng: np.random.Generator,
                       batch: int = 64, max_tries: int = 200_000) -> np.ndarray:
    """Random sequential adsorption: n points in a disc with pairwise distance >= d_min (um).

    Candidates come in batches; each is tested against the accepted points (seeding only, not in
    the time step). Raises ValueError if the disc cannot hold n points at that distance.
    """
    pts = np.empty((n, 2))
    k = 0
    tries = 0
    while k < n:
        if tries > max_tries:
            raise ValueError(f"seeding: could not place {n} cells at minimum distance {d_min:.2f} um"
                             f" in a disc of radius {radius:.1f} um (placed {k}); lower "
                             f"seed_min_distance")
        r = radius * np.sqrt(rng.random(batch))
        phi = rng.uniform(0.0, 2.0 * np.pi, batch)
        cand = np.stack([r * np.cos(phi), r * np.sin(phi)], axis=1)
        tries += batch
        for c in cand:
            if k == n:
                break
            if k == 0 or np.min(((pts[:k] - c) ** 2).sum(axis=1)) >= d_min * d_min:
                pts[k] = c
                k += 1
    return pts


def seed_monolayer(p: Params, rng: np.random.Generator) -> State:
    """Cells at t = 0: RSA in the Table 1 disc, optional relaxation, v = 0, eta stationary."""
    n = p.n_cells
    d_min = p.seed_min_distance * hexagonal_spacing(n, p.diameter)
    x = random_disc_points(n, 0.5 * p.diameter, d_min, rng)
    steps = int(round(p.seed_relax_time / p.dt))
    for _ in range(steps):  # overdamped relaxation under F_int and friction only
        nb, _ = find_neighbours(x, p)
        x = x + p.dt * interaction_force(x, nb, p) / p.alpha
    eta = rng.standard_normal((n, 2)) * np.sqrt(1.0 / (2.0 * p.tau))
    return State(x=x, v=np.zeros((n, 2)), eta=eta, ids=np.arange(n, dtype=np.int64),
                 parent=np.full(n, -1, dtype=np.int64), birth=np.zeros(n), t=0.0, next_id=n)
