"""Time integrators for dv/dt = -c v + R(x, v), dx/dt = v. They know no biology.

c: (N,) linear rate (1/h); R: (N, 2) the rest of the acceleration (um/h^2), evaluated at the
start of the step with the noise of the step start. `rest_fn(x, v)` re-evaluates R at other
(x, v) with neighbours, border and the end-of-step noise held fixed (used by `heun`).
All return (x_new, v_new). `SCHEMES` maps each scheme's config name to its function (the one
place the names are written); `stability_bound` gives the linear stability bound of each, from
the stiffest rate of friction + alignment (`stiffest_rate`), and `check_time_step` warns before
a run whose dt exceeds it (the linear stability theory beyond that is `numerics.stability`).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable

import numpy as np

from ..config.params import SCHEME_NAMES

RestFn = Callable[[np.ndarray, np.ndarray], np.ndarray]


def _phi(c: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """exp(-c dt), phi1 = (1 - e^{-c dt})/c, phi2 = (dt - phi1)/c, stable as c -> 0.

    Where c takes only two values (friction plus the alignment self-term does), they are
    evaluated for those two and spread by `np.where`: the same numbers, without the
    transcendental functions over every cell."""
    if c.ndim == 1 and len(c) > 2:
        lo, hi = c.min(), c.max()
        two = c == hi
        if np.all(two | (c == lo)):
            e, phi1, phi2 = _phi(np.array([lo, hi]), dt)
            return np.where(two, e[1], e[0]), np.where(two, phi1[1], phi1[0]), \
                np.where(two, phi2[1], phi2[0])
    cdt = c * dt
    e = np.exp(-cdt)
    small = cdt < 1e-8
    safe = np.where(small, 1.0, c)
    phi1 = np.where(small, dt * (1 - 0.5 * cdt), -np.expm1(-cdt) / safe)
    phi2 = np.where(small, 0.5 * dt * dt * (1 - cdt / 3.0), (dt - phi1) / safe)
    return e, phi1, phi2


def exponential(x, v, c, R, dt: float, rest_fn: RestFn | None = None):
    """Exponential Euler: the -c v part exact over the step, R held fixed.

    v(dt) = v e^{-c dt} + R phi1;  x(dt) = x + v phi1 + R phi2 (exact for constant R).
    Unconditionally stable for the linear part; |v| contracts whenever |R| does.
    """
    e, phi1, phi2 = _phi(np.asarray(c, dtype=float), dt)
    return x + v * phi1[:, None] + R * phi2[:, None], v * e[:, None] + R * phi1[:, None]


def euler_maruyama(x, v, c, R, dt: float, rest_fn: RestFn | None = None):
    """Explicit Euler(-Maruyama): x += v dt, v += (-c v + R) dt. Stable for dt < 2 / lambda_max."""
    a = -np.asarray(c)[:, None] * v + R
    return x + dt * v, v + dt * a


def heun(x, v, c, R, dt: float, rest_fn: RestFn | None = None):
    """Stochastic Heun (explicit trapezoid): second order in the deterministic part.

    Predictor: Euler; corrector: average of the slopes at the start and at the predictor, the
    second evaluated by rest_fn with the end-of-step noise (trapezoidal noise integral).
    """
    c = np.asarray(c)[:, None]
    a0 = -c * v + R
    xp, vp = x + dt * v, v + dt * a0
    R1 = rest_fn(xp, vp) if rest_fn is not None else R
    a1 = -c * vp + R1
    return x + 0.5 * dt * (v + vp), v + 0.5 * dt * (a0 + a1)


#: The schemes by config name (leadercells.config.params.SCHEME_NAMES, in that order).
SCHEMES = dict(zip(SCHEME_NAMES, (exponential, euler_maruyama, heun)))
#: The explicit schemes: stable only below 2 / (alpha + 2 beta).
EXPLICIT = ("euler_maruyama", "heun")


def stiffest_rate(p) -> float:
    """alpha + 2 beta (1/h): the largest eigenvalue magnitude of friction + alignment, reached
    by the alternating mode (each cell against the mean of its neighbours, eigenvalue -1 of M in
    `numerics.stability.velocity_operator`)."""
    return p.alpha + 2.0 * p.beta


def stability_bound(scheme: str, lambda_max: float) -> float | None:
    """Largest stable dt (h) of the linear part for a stiffest rate lambda_max (1/h), or None.

    Euler and Heun on the real-negative axis: dt < 2 / lambda_max. Exponential: no linear bound.
    """
    if scheme in EXPLICIT:
        return 2.0 / lambda_max
    return None


def check_time_step(p) -> None:
    """Warn when dt exceeds the known linear stability bound of the scheme (p: a `Params`)."""
    bound = stability_bound(p.integrator, stiffest_rate(p))
    if bound is not None and p.dt > bound:
        warnings.warn(f"dt = {p.dt:.4g} h exceeds the {p.integrator} stability bound "
                      f"2/(alpha + 2 beta) = {bound:.4g} h; expect a blow-up. Use dt <= "
                      f"{0.9 * bound:.4g} h or integrator: exponential", RuntimeWarning,
                      stacklevel=3)
