"""Forces of Eq 1: small pure functions of (state arrays, params, neighbours) -> arrays.

Units: positions um, velocities um/h, accelerations (called forces, as in the paper) um/h^2.
`neighbours` is an (N, K) int array of neighbour indices padded with -1.
"""

from __future__ import annotations

import numpy as np

from ..params import Params


def interaction_magnitude(r: np.ndarray, p: Params) -> np.ndarray:
    """Eq 2: pair force along e_ij (positive = repulsive), um/h^2, at distances r (um).

    F = U0 r exp(-(r/A0)^2) + u1_sign U1 (r - A1) H(r - A1) + U2 exp(-r/A2) - U3 (r - A3)^2 H(r - A3)
    """
    r = np.asarray(r, dtype=float)
    f = p.U0 * r * np.exp(-(r / p.A0) ** 2) + p.U2 * np.exp(-r / p.A2)
    f = f + p.u1_sign * p.U1 * np.clip(r - p.A1, 0.0, None)
    f = f - p.U3 * np.clip(r - p.A3, 0.0, None) ** 2
    return f


def equilibrium_distance(p: Params) -> float:
    """The zero of Eq 2 between repulsion and attraction (um), found by bisection."""
    from scipy.optimize import brentq

    r = np.linspace(0.5, 100.0, 2000)
    f = interaction_magnitude(r, p)
    idx = np.flatnonzero((f[:-1] > 0) & (f[1:] <= 0))
    if len(idx) == 0:
        raise ValueError("Eq 2 has no repulsive-to-attractive zero in (0.5, 100) um")
    k = idx[0]
    return float(brentq(lambda s: float(interaction_magnitude(s, p)), r[k], r[k + 1]))


def interaction_force(x: np.ndarray, neighbours: np.ndarray, p: Params) -> np.ndarray:
    """Sum over neighbours of F_int(r_ij) e_ij (Eq 2), (N, 2) um/h^2."""
    valid = neighbours >= 0
    j = np.where(valid, neighbours, np.arange(len(x))[:, None])  # padding points at i itself
    dx = x[:, 0:1] - x[:, 0][j]                                 # (N, K), from j to i
    dy = x[:, 1:2] - x[:, 1][j]
    r = np.sqrt(dx * dx + dy * dy)
    ok = valid & (r > 0)
    safe = np.where(ok, r, 1.0)
    w = np.where(ok, interaction_magnitude(safe, p) / safe, 0.0)
    return np.stack([(w * dx).sum(axis=1), (w * dy).sum(axis=1)], axis=1)


def neighbour_count(neighbours: np.ndarray) -> np.ndarray:
    """(N,) number of neighbours N_i."""
    return (neighbours >= 0).sum(axis=1)


def neighbour_mean_velocity(v: np.ndarray, neighbours: np.ndarray) -> np.ndarray:
    """(N, 2) mean velocity of each cell's neighbours (0 where it has none), um/h."""
    valid = neighbours >= 0
    j = np.where(valid, neighbours, 0)
    n = np.maximum(valid.sum(axis=1), 1)
    sx = np.where(valid, v[:, 0][j], 0.0).sum(axis=1)
    sy = np.where(valid, v[:, 1][j], 0.0).sum(axis=1)
    return np.stack([sx / n, sy / n], axis=1)


def alignment(v: np.ndarray, neighbours: np.ndarray, p: Params) -> np.ndarray:
    """Vicsek alignment (beta/N_i) sum_j (v_j - v_i), (N, 2) um/h^2."""
    has = (neighbour_count(neighbours) > 0)[:, None]
    return p.beta * has * (neighbour_mean_velocity(v, neighbours) - v)


def linear_rate(neighbours: np.ndarray, p: Params) -> np.ndarray:
    """(N,) rate c_i (1/h) of the part of Eq 1 linear in v_i: friction + alignment self-term.

    dv_i/dt = -c_i v_i + beta <v_j> + ..., with c_i = alpha + beta [N_i > 0].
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
    out = np.zeros((n, 2))
    if len(loop) == 0:
        return out
    mag = border_force(H, p) + cable_force(H, p) + bending_force(H, d2H, p)
    np.add.at(out, loop, mag[:, None] * normals)
    return out


def deterministic_rest(x, v, neighbours, contour, p: Params) -> np.ndarray:
    """Everything in dv/dt except -c_i v_i and the noise: beta <v_j> + F_int + contour, (N, 2)."""
    has = (neighbour_count(neighbours) > 0)[:, None]
    return p.beta * has * neighbour_mean_velocity(v, neighbours) \
        + interaction_force(x, neighbours, p) + contour


def total_force(x, v, eta, neighbours, sigma, loop, normals, H, d2H, p: Params):
    """Eq 1 summed in one place, split for the integrators: dv/dt = -c v + R.

    Returns c (N,) 1/h (friction + alignment self-term) and R (N, 2) um/h^2: alignment's
    neighbour mean, F_int (Eq 2), the contour forces on border cells (Eq 5, Eq 6, cable) and the
    noise sigma(rho) eta (Eq 3-4).
    """
    contour = contour_force(len(x), loop, normals, H, d2H, p)
    R = deterministic_rest(x, v, neighbours, contour, p) + sigma[:, None] * eta
    return linear_rate(neighbours, p), R
