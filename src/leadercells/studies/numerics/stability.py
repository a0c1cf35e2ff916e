"""Linear stability theory of the time step, in one place.

The velocities obey dv/dt = -c v + beta <v_j> + (terms independent of v): friction plus the
alignment self-term c_i = alpha + beta [N_i > 0] and the neighbour mean (`model.forces`). Its
eigenvalues set the largest stable dt of an explicit scheme: `stiffest_rate` (alpha + 2 beta,
the alternating mode) gives the bound the simulator warns with (`stability_bound`,
`check_time_step`); `linear_rates` gives the eigenvalues on an actual neighbour graph and
`linear_bound` / `linear_growth` the bound and per-step growth they predict; `amplification`
is the growth on the two extreme modes. `growth_factor` and `failure_info` read what a failed
run observed (its NumericalInstability), to set beside the prediction.
Units: 1/h for rates, h for time steps.
"""

from __future__ import annotations

import math

import numpy as np

from ...core.integrators import check_time_step, stability_bound, stiffest_rate  # noqa: F401
from ...model import forces
from ...model.neighbours import find_neighbours


def amplification(scheme: str, dt: float, alpha: float, beta: float) -> float:
    """Largest per-step growth factor of the linear velocity modes (friction + alignment).

    dv/dt = -(alpha + beta) v + beta mu v, mu in [-1, 1] the alignment eigenvalue (mu = -1: the
    alternating mode, rate alpha + 2 beta). Euler: |1 - z|; Heun: |1 - z + z^2/2| with z =
    (alpha + beta - beta mu) dt; exponential (friction exact, alignment held):
    |e^{-c dt} + (beta mu / c)(1 - e^{-c dt})|, c = alpha + beta. > 1 means a geometric blow-up.
    """
    c = alpha + beta
    out = 0.0
    for mu in (-1.0, 1.0):
        z = (c - beta * mu) * dt
        if scheme == "euler_maruyama":
            g = abs(1 - z)
        elif scheme == "heun":
            g = abs(1 - z + 0.5 * z * z)
        elif scheme == "exponential":
            e = math.exp(-c * dt)
            g = abs(e + (beta * mu / c) * (1 - e)) if c > 0 else 1.0
        else:
            raise ValueError(f"unknown scheme {scheme!r}")
        out = max(out, g)
    return out


def velocity_operator(neighbours, p) -> np.ndarray:
    """(N, N) matrix L (1/h) of the part of Eq 1 linear in the velocities, friction and
    alignment: dv_i/dt = (L v)_i + terms independent of v, per component. It is the split the
    simulator integrates, taken from `model.forces`: L = -diag(c) + beta M, with c =
    `forces.linear_rate` (alpha + beta [N_i > 0]) and M the matrix of
    `forces.neighbour_mean_velocity` (M_ij = 1/N_i for the neighbours j of i), read off by
    applying it to the unit vectors. neighbours: (N, K) padded with -1."""
    nh = forces.neighbourhood(neighbours)
    n = len(nh.count)
    M = np.zeros((n, n))
    unit = np.zeros((n, 2))
    for k in range(0, n, 2):                     # two unit vectors per call, one per component
        cols = [k, k + 1][:n - k]
        unit[:] = 0.0
        unit[cols, range(len(cols))] = 1.0
        M[:, cols] = forces.neighbour_mean_velocity(unit, nh)[:, :len(cols)]
    return -np.diag(forces.linear_rate(nh, p)) + p.beta * M


def linear_rates(x: np.ndarray, p) -> np.ndarray:
    """Eigenvalues (1/h, complex) of `velocity_operator` on the simulator's neighbour graph at
    positions x (N, 2) um. alpha + 2 beta bounds |L| from above (the eigenvalues of M lie in the
    unit disc); for a packed sheet M's most negative eigenvalue is near -1/2."""
    nb, _ = find_neighbours(np.asarray(x, float), p)
    return np.linalg.eigvals(velocity_operator(nb, p))


def linear_growth(scheme: str, dt: float, rates: np.ndarray) -> float:
    """Largest |amplification| per step over the eigenvalues `rates` of L (see linear_rates):
    Euler |1 + z|, Heun |1 + z + z^2/2|, z = dt lambda. NaN for the exponential scheme (its
    linear part contracts; see `amplification`)."""
    z = dt * np.asarray(rates, complex)
    if scheme == "euler_maruyama":
        return float(np.abs(1 + z).max(initial=0.0))
    if scheme == "heun":
        return float(np.abs(1 + z + 0.5 * z * z).max(initial=0.0))
    return float("nan")


def linear_bound(scheme: str, rates: np.ndarray) -> float:
    """Largest dt (h) with linear_growth < 1 (scanned on a geometric grid of 0.1 % steps from
    1e-4 h); NaN for the exponential scheme."""
    if scheme not in ("euler_maruyama", "heun"):
        return float("nan")
    grid = np.geomspace(1e-4, 10.0, 11600)
    for i, dt in enumerate(grid):
        if linear_growth(scheme, dt, rates) >= 1.0:
            return float(grid[i - 1]) if i else float("nan")
    return float(grid[-1])


def growth_factor(speed_trace: np.ndarray, last: int = 5) -> float:
    """Geometric-mean growth per step of the largest speed over the last `last` steps before a
    failure: exp(mean(diff(log v))). speed_trace: (steps, 2) of (t, max |v|); non-finite and
    non-positive speeds (the failing step may be NaN) are dropped. NaN with < 2 usable points."""
    tr = np.asarray(speed_trace, float).reshape(-1, 2)
    v = tr[:, 1]
    v = v[np.isfinite(v) & (v > 0)]
    if len(v) < 2:
        return float("nan")
    v = v[-(last + 1):]
    return float(np.exp(np.mean(np.diff(np.log(v)))))


def failure_info(err, last: int = 5) -> dict:
    """Columns of a failed run from its NumericalInstability (time to failure, growth factor)."""
    tr = np.asarray(getattr(err, "speed_trace", np.empty((0, 2))), float).reshape(-1, 2)
    finite = tr[np.isfinite(tr[:, 1]), 1] if len(tr) else np.empty(0)
    return {
        "stable": False,
        "fail_t_h": float(getattr(err, "t", np.nan)),
        "fail_step": int(getattr(err, "step", -1)),
        "fail_displacement_um": float(getattr(err, "max_displacement", np.nan)),
        "suggested_dt": float(getattr(err, "suggested_dt", np.nan)),
        "growth_factor": growth_factor(tr, last),
        "fail_speed_start": float(finite[0]) if len(finite) else np.nan,
        "fail_speed_end": float(finite[-1]) if len(finite) else np.nan,
        "failure": str(err).split(";")[0],
    }
