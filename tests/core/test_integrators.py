"""The time integrators called directly, on equations whose solutions are known in closed form.

dv/dt = -c v + R(x, v), dx/dt = v (integrators.py). Units: um, h.
"""

import numpy as np
import pytest

from leadercells.core import integrators
from leadercells.studies.numerics.stability import stability_bound

C = np.array([0.0, 1e-9, 0.7, 21.3, 121.3])      # 1/h: no friction, tiny, slow, alpha, alpha + 2 beta
X0 = np.array([[0.0, 0.0], [1.0, -2.0], [3.0, 4.0], [-5.0, 0.5], [10.0, 10.0]])    # um
V0 = np.array([[1.0, 0.0], [0.0, 2.0], [-3.0, 1.0], [40.0, -7.0], [-100.0, 50.0]])  # um/h
R = np.array([[5.0, -1.0], [0.0, 3.0], [2.0, 2.0], [800.0, 100.0], [-50.0, 1900.0]])  # um/h^2


def constant_force_solution(t):
    """Closed form of dv/dt = -c v + R with R constant; where c t < 1e-6 its Taylor series to
    first order in c t (the closed form cancels digits there; c = 0 is uniform acceleration)."""
    c = C[:, None]
    small = c * t < 1e-6
    with np.errstate(divide="ignore", invalid="ignore"):
        e = np.exp(-c * t)
        v = np.where(small, V0 * e + R * t * (1 - c * t / 2), V0 * e + R * (1 - e) / c)
        x = np.where(small, X0 + V0 * t * (1 - c * t / 2) + R * t * t / 2 * (1 - c * t / 3),
                     X0 + (V0 - R / c) * (1 - e) / c + R * t / c)
    return x, v


@pytest.mark.parametrize("dt,steps", [(0.5, 1), (0.05, 10), (1 / 60, 30), (0.2, 50)])
def test_exponential_euler_is_exact_for_a_constant_force(dt, steps):
    x, v = X0.copy(), V0.copy()
    for _ in range(steps):
        x, v = integrators.exponential(x, v, C, R, dt)
    x_ref, v_ref = constant_force_solution(dt * steps)
    np.testing.assert_allclose(v, v_ref, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(x, x_ref, rtol=1e-9, atol=1e-9)


# A damped oscillator: dv/dt = -c v - k x, i.e. R(x, v) = -k x evaluated by the integrator.
K, CD, T_END = 40.0, 3.0, 1.0          # 1/h^2, 1/h, h
XO, VO = np.array([[2.0, -1.0]]), np.array([[0.5, 3.0]])


def oscillator_exact(t):
    """x(t) of x'' + CD x' + K x = 0 (underdamped) from XO, VO."""
    g, w = CD / 2, np.sqrt(K - CD * CD / 4)
    a, b = XO, (VO + g * XO) / w
    return np.exp(-g * t) * (a * np.cos(w * t) + b * np.sin(w * t))


def oscillator_error(scheme, dt):
    x, v = XO.copy(), VO.copy()
    c = np.array([CD])
    rest = lambda x, v: -K * x  # noqa: E731
    for _ in range(int(round(T_END / dt))):
        x, v = scheme(x, v, c, rest(x, v), dt, rest)
    return float(np.abs(x - oscillator_exact(T_END)).max())


@pytest.mark.parametrize("name,order", [("euler_maruyama", 1), ("heun", 2), ("exponential", 1)])
def test_observed_order_on_a_linear_ode(name, order):
    dts = np.array([1 / 50, 1 / 100, 1 / 200, 1 / 400, 1 / 800])
    err = np.array([oscillator_error(integrators.SCHEMES[name], dt) for dt in dts])
    assert (np.diff(err) < 0).all(), err                              # converges
    slope = np.polyfit(np.log(dts), np.log(err), 1)[0]
    assert slope == pytest.approx(order, abs=0.1), (name, slope, err)


def test_stability_bound_of_the_explicit_schemes():
    # dv/dt = -lambda v: Euler's factor 1 - lambda dt leaves [-1, 1] at dt = 2 / lambda
    lam = 121.3
    bound = stability_bound("euler_maruyama", lam)
    assert bound == pytest.approx(2 / lam)
    for scheme in ("euler_maruyama", "heun"):
        for dt, grows in ((0.98 * bound, False), (1.02 * bound, True)):
            x, v = np.zeros((1, 2)), np.ones((1, 2))
            for _ in range(400):
                x, v = integrators.SCHEMES[scheme](x, v, np.array([lam]), np.zeros((1, 2)), dt,
                                                   lambda x, v: np.zeros((1, 2)))
            assert (np.abs(v).max() > 1) == grows, (scheme, dt)
    assert stability_bound("exponential", lam) is None
