"""Forces of Eq 1: small pure functions of (state arrays, params, neighbours) -> arrays.

Units: positions um, velocities um/h, accelerations (called forces, as in the paper) um/h^2.
`neighbours` is a `Neighbourhood` (the relation as a list of pairs, what a step prepares) or an
(N, K) int array of neighbour indices padded with -1.
"""

from __future__ import annotations

import numpy as np

from ..config.params import Params
from .neighbours import Neighbourhood


def interaction_magnitude(r: np.ndarray, p: Params) -> np.ndarray:
    """Eq 2: pair force along e_ij (positive = repulsive), um/h^2, at distances r (um).

    F = U0 r exp(-(r/A0)^2) + u1_sign U1 (r - A1) H(r - A1) + U2 exp(-r/A2) - U3 (r - A3)^2 H(r - A3)
    """
    r = np.asarray(r, dtype=float)
    f = p.U0 * r * np.exp(-(r / p.A0) ** 2) + p.U2 * np.exp(-r / p.A2)
    f += p.u1_sign * p.U1 * np.maximum(r - p.A1, 0.0)
    f -= p.U3 * np.maximum(r - p.A3, 0.0) ** 2
    return f


def equilibrium_distance(p: Params) -> float:
    """The zero of Eq 2 between repulsion and attraction (um): bracketed on a grid, then brentq."""
    from scipy.optimize import brentq

    r = np.linspace(0.5, 100.0, 2000)
    f = interaction_magnitude(r, p)
    idx = np.flatnonzero((f[:-1] > 0) & (f[1:] <= 0))
    if len(idx) == 0:
        raise ValueError("Eq 2 has no repulsive-to-attractive zero in (0.5, 100) um")
    k = idx[0]
    return float(brentq(lambda s: float(interaction_magnitude(s, p)), r[k], r[k + 1]))


def neighbourhood(neighbours) -> Neighbourhood:
    """The `Neighbourhood` of an (N, K) neighbour array padded with -1 (returned as is if given)."""
    if isinstance(neighbours, Neighbourhood):
        return neighbours
    return Neighbourhood.from_padded(np.asarray(neighbours))


def interaction_force(x: np.ndarray, neighbours, p: Params) -> np.ndarray:
    """Sum over neighbours of F_int(r_ij) e_ij (Eq 2), (N, 2) um/h^2.

    neighbours: (N, K) padded with -1, or its `Neighbourhood`. Coincident cells (r = 0) exert
    no force on each other.
    """
    nh = neighbourhood(neighbours)
    px = np.ascontiguousarray(x[:, 0])
    py = np.ascontiguousarray(x[:, 1])
    dx = np.take(px, nh.i, mode="clip")
    dx -= np.take(px, nh.j, mode="clip")                       # from j to i
    dy = np.take(py, nh.i, mode="clip")
    dy -= np.take(py, nh.j, mode="clip")
    r = dx * dx
    r += dy * dy
    np.sqrt(r, out=r)
    ok = r > 0
    safe = np.where(ok, r, 1.0)
    w = interaction_magnitude(safe, p)
    w /= safe
    w *= ok
    dx *= w
    dy *= w
    return np.stack([nh.sum_over(dx), nh.sum_over(dy)], axis=1)


def neighbour_count(neighbours) -> np.ndarray:
    """(N,) number of neighbours N_i."""
    return neighbourhood(neighbours).count


def neighbour_mean_velocity(v: np.ndarray, neighbours) -> np.ndarray:
    """(N, 2) mean velocity of each cell's neighbours (0 where it has none), um/h."""
    nh = neighbourhood(neighbours)
    vx = np.ascontiguousarray(v[:, 0])
    vy = np.ascontiguousarray(v[:, 1])
    if nh.symmetric:
        sx = nh.sum_over(np.take(vx, nh.j, mode="clip"), np.take(vx, nh.i, mode="clip"))
        sy = nh.sum_over(np.take(vy, nh.j, mode="clip"), np.take(vy, nh.i, mode="clip"))
    else:
        sx = nh.sum_over(np.take(vx, nh.j, mode="clip"))
        sy = nh.sum_over(np.take(vy, nh.j, mode="clip"))
    s = np.stack([sx, sy], axis=1)
    s /= np.maximum(nh.count, 1)[:, None]
    return s


def linear_rate(neighbours, p: Params) -> np.ndarray:
    """(N,) rate c_i (1/h) of the part of Eq 1 linear in v_i: friction + alignment self-term.

    dv_i/dt = -c_i v_i + beta <v_j> + ..., with c_i = alpha + beta [N_i > 0]. Friction and the
    Vicsek alignment (beta/N_i) sum_j (v_j - v_i) of Eq 1 are split this way, -c_i v_i here and
    beta <v_j> (`neighbour_mean_velocity`) in R, so that the exponential integrator takes the
    self-term exactly.
    """
    return p.alpha + p.beta * (neighbour_count(neighbours) > 0)


def noise_amplitude(rho: np.ndarray, p: Params) -> tuple[np.ndarray, int]:
    """Eq 3: sigma(rho) = sigma0 + (sigma1 - sigma0)(1 - rho/rho0), clipped at 0 (um/h^(3/2)).

    Returns (sigma (N,), number of cells clipped at 0). With clip_density_ratio, rho/rho0 is first
    clipped to [0, 1].
    """
    ratio = rho / p.rho0
    if p.clip_density_ratio:
        ratio = np.clip(ratio, 0.0, 1.0)
    sigma = p.sigma0 + (p.sigma1 - p.sigma0) * (1.0 - ratio)
    clipped = sigma < 0
    return np.where(clipped, 0.0, sigma), int(clipped.sum())


def border_force(H: np.ndarray, p: Params) -> np.ndarray:
    """Eq 6: curvature-dependent motility along the outward normal, (L,) um/h^2."""
    convex = np.minimum((p.Fmax / p.Hmax) * np.abs(H), p.Fmax)
    return np.where(H > 0, p.F0, convex)


def cable_force(H: np.ndarray, p: Params) -> np.ndarray:
    """Acto-myosin cable on concave border cells (H > 0, or |H| < cable_flat_eps), (L,) along n.

    Positive (outward) for cable_direction outward, negative (a purse string) for inward.
    """
    on = (H > 0) | (np.abs(H) < p.cable_flat_eps)
    sign = 1.0 if p.cable_direction == "outward" else -1.0
    return np.where(on, sign * p.Fcable, 0.0)


def bending_force(H: np.ndarray, d2H_ds2: np.ndarray, p: Params) -> np.ndarray:
    """Eq 5: F_bend = -kappa d2H/ds2 + (3/2) kappa H^3, (L,) um/h^2 along n."""
    if not p.bending:
        return np.zeros_like(H)
    return -p.kappa * d2H_ds2 + 1.5 * p.kappa * H ** 3


def contour_force(n: int, loop: np.ndarray, normals: np.ndarray, H: np.ndarray,
                  d2H: np.ndarray, p: Params) -> np.ndarray:
    """(N, 2) sum of Eq 6, cable and Eq 5 forces placed on the border cells along n_i."""
    if len(loop) == 0:
        return np.zeros((n, 2))
    mag = border_force(H, p) + cable_force(H, p) + bending_force(H, d2H, p)
    # bincount, not a fancy +=: a pinch cell visited twice by the loop gets both terms
    return np.stack([np.bincount(loop, mag * normals[:, 0], n),
                     np.bincount(loop, mag * normals[:, 1], n)], axis=1)


def deterministic_rest(x, v, neighbours, contour, p: Params) -> np.ndarray:
    """Everything in dv/dt except -c_i v_i and the noise: beta <v_j> + F_int + contour, (N, 2).

    beta <v_j> is 0 for a cell without neighbours, as <v_j> is.
    """
    nh = neighbourhood(neighbours)
    out = interaction_force(x, nh, p)
    out += p.beta * neighbour_mean_velocity(v, nh)
    out += contour
    return out


def total_force(x, v, eta, neighbours, sigma, loop, normals, H, d2H, p: Params):
    """Eq 1 summed in one place, split for the integrators: dv/dt = -c v + R.

    neighbours: (N, K) padded with -1, or its `Neighbourhood` (prepared once per step).
    Returns c (N,) 1/h (friction + alignment self-term) and R (N, 2) um/h^2: alignment's
    neighbour mean, F_int (Eq 2), the contour forces on border cells (Eq 5, Eq 6, cable) and the
    noise sigma(rho) eta (Eq 3-4).
    """
    nh = neighbourhood(neighbours)
    R = deterministic_rest(x, v, nh, contour_force(len(x), loop, normals, H, d2H, p), p)
    R += sigma[:, None] * eta
    return linear_rate(nh, p), R
