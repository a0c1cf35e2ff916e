"""Stability where methods fail: each scheme past its limit stops with NumericalInstability and a
useful message (never NaN in a file, never a silent clip); just below the limit it runs."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from testkit import CONFIG, hex_patch, quiet_overrides, state_at

import leadercells as lc
from leadercells.studies import numerics as nm
from leadercells.studies.numerics import stiffest_rate


def run(dt, integrator, hours=1.5, substrate="33kPa", initial=None, **over):
    p = lc.resolve_params(CONFIG, substrate, dict(over, dt=dt, record_interval=dt,
                                                  integrator=integrator))
    end = round(hours / dt) * dt
    return lc.simulate(substrate, 0, hours=end, params=p, record=[0.0, end], initial=initial)


@pytest.mark.parametrize("integrator", ["euler_maruyama", "heun"])
def test_explicit_schemes_fail_above_and_run_below_their_bound(integrator):
    p = lc.resolve_params(CONFIG, "33kPa")
    bound = 2.0 / stiffest_rate(p)                          # 0.0165 h at 33 kPa
    with pytest.warns(RuntimeWarning, match=f"{bound:.4g} h"):
        with pytest.raises(lc.NumericalInstability) as err:
            run(0.03, integrator)
    msg = str(err.value)
    assert integrator in msg and "dt = 0.03 h" in msg and "Try dt <=" in msg
    assert "stability bound" in msg
    ds = run(0.9 * bound, integrator)
    assert np.isfinite(ds.max_step_displacement.values).all()


def test_exponential_fails_when_cells_move_over_half_a_spacing():
    with pytest.raises(lc.NumericalInstability) as err:
        run(0.25, "exponential", hours=3.0)
    msg = str(err.value)
    assert "largest per-step displacement" in msg and "spacing" in msg and "Try dt <=" in msg
    ds = run(0.05, "exponential", hours=3.0)
    assert float(ds.max_step_displacement.max()) < 0.5 * 15.9


@pytest.mark.filterwarnings("ignore:dt = 0.5 h exceeds")
@pytest.mark.parametrize("integrator", ["exponential", "euler_maruyama", "heun"])
def test_freshly_divided_pair(integrator):
    pair = state_at([[0.0, 0.0], [5.0, 0.0]])               # division_distance apart
    ok = run(0.01, integrator, hours=2.0, initial=pair, **quiet_overrides())
    r = np.hypot(float(ok.x[-1, 1] - ok.x[-1, 0]), float(ok.y[-1, 1] - ok.y[-1, 0]))
    assert r > 10.0                                         # pushed apart, no blow-up
    with pytest.raises(lc.NumericalInstability):
        run(0.5, integrator, hours=2.0, initial=pair, **quiet_overrides())


def test_compressed_patch():
    patch = state_at(hex_patch(6.0))                          # spacing 6 um, Eq 2 zero 15.9 um
    with pytest.raises(lc.NumericalInstability):
        run(0.2, "exponential", hours=1.0, initial=patch, **quiet_overrides())
    ds = run(1 / 60, "exponential", hours=1.0, initial=patch, **quiet_overrides())
    assert np.isfinite(ds.max_step_displacement.values).all()


def test_unstable_cli_run_writes_no_file(tmp_path):
    out = tmp_path / "run.nc"
    res = subprocess.run([sys.executable, "-m", "leadercells.cli", "simulate", "--substrate",
                          "33kPa", "--seed", "0", "--out", str(out), "--config", str(CONFIG),
                          "--hours", "2", "--quiet", "--set", "integrator=euler_maruyama",
                          "--set", "dt=0.05", "--set", "record_interval=0.1"],
                         capture_output=True, text=True)
    assert res.returncode == 3 and "numerical instability" in res.stderr
    assert list(tmp_path.iterdir()) == []


def test_amplification_matches_the_linear_bound():
    alpha, beta = 21.3, 50.0
    bound = 2 / (alpha + 2 * beta)
    for scheme in ("euler_maruyama", "heun"):
        assert nm.amplification(scheme, 0.99 * bound, alpha, beta) < 1
        assert nm.amplification(scheme, 1.01 * bound, alpha, beta) > 1
    for dt in (1e-3, 1 / 60, 0.2, 5.0):
        assert nm.amplification("exponential", dt, alpha, beta) < 1
    assert nm.amplification("euler_maruyama", 0.03, alpha, beta) == pytest.approx(
        abs(1 - (alpha + 2 * beta) * 0.03))


def test_velocity_operator_is_the_simulators_split_and_has_the_known_modes():
    p = lc.resolve_params(CONFIG, "33kPa")
    a, b = p.alpha, p.beta
    # two mutual neighbours and a lone cell: modes -alpha (together), -(alpha + 2 beta)
    # (alternating) and -alpha (no neighbours, friction only)
    nb = np.array([[1, -1], [0, -1], [-1, -1]])
    L = nm.velocity_operator(nb, p)
    np.testing.assert_allclose(L, [[-(a + b), b, 0], [b, -(a + b), 0], [0, 0, -a]])
    assert nm.stiffest_rate(p) == pytest.approx(a + 2 * b)
    np.testing.assert_allclose(np.sort(np.linalg.eigvals(L).real), [-(a + 2 * b), -a, -a])
    # on an irregular graph, L v is what the simulator's force split gives: -c v + beta <v_j>
    from leadercells.model import forces
    rng = np.random.default_rng(3)
    nb = np.array([[1, 2, -1], [0, -1, -1], [0, 1, 3], [-1, -1, -1], [3, 2, 0]])
    v = rng.normal(size=(5, 2))
    split = -forces.linear_rate(nb, p)[:, None] * v + b * forces.neighbour_mean_velocity(v, nb)
    np.testing.assert_allclose(nm.velocity_operator(nb, p) @ v, split, rtol=1e-12)


def test_growth_factor_and_stability_summary_on_fake_failure_traces():
    t = np.arange(1, 9) * 0.02
    v = 50.0 * 1.5 ** np.arange(8)
    trace = np.c_[t, v]
    assert nm.growth_factor(trace) == pytest.approx(1.5)
    trace_nan = np.r_[trace, [[0.18, np.nan]]]            # the failing step may be NaN
    assert nm.growth_factor(trace_nan) == pytest.approx(1.5)
    assert np.isnan(nm.growth_factor(trace[:1]))

    class Fake(lc.NumericalInstability):
        pass

    err = Fake("step 9 (t = 0.18 h) ...; Try dt", step=9, t=0.18, dt=0.02, max_displacement=9.0,
               suggested_dt=0.015, speed_trace=trace_nan)
    info = nm.failure_info(err)
    assert info["stable"] is False and info["fail_t_h"] == 0.18 and info["fail_step"] == 9
    assert info["growth_factor"] == pytest.approx(1.5)

    rows = []
    for sub, fail_above in (("9.4kPa", 0.02), ("33kPa", 0.01)):
        for dt in (0.005, 0.01, 0.02, 0.05):
            stable = dt <= fail_above
            rows.append({"part": "pathwise", "kind": "dt", "scheme": "euler_maruyama",
                         "substrate": sub, "dt": dt, "stable": stable, "bound_dt": 0.0165,
                         "predicted_growth": 2.0, "fail_t_h": np.nan if stable else 10 * dt,
                         "fail_step": np.nan if stable else 10,
                         "growth_factor": np.nan if stable else 1.4})
    rows.append({**rows[0], "kind": "shortcut", "stable": False})   # not a ladder run: ignored
    s = nm.stability_summary(pd.DataFrame(rows)).set_index("substrate")
    assert s.loc["9.4kPa", "largest_stable_dt"] == 0.02
    assert s.loc["9.4kPa", "smallest_failing_dt"] == 0.05
    assert s.loc["33kPa", "largest_stable_dt"] == 0.01
    assert s.loc["33kPa", "smallest_failing_dt"] == 0.02
    assert s.loc["33kPa", "fail_t_h"] == pytest.approx(0.2)
    assert s.loc["33kPa", "n_failed"] == 2
    assert s.loc["33kPa", "stable_to_bound"] == pytest.approx(0.01 / 0.0165)
