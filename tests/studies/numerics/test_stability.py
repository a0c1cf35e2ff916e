"""Stability where methods fail: each scheme past its limit stops with NumericalInstability and a
useful message (never NaN in a file, never a silent clip); just below the limit it runs."""

import subprocess
import sys

import numpy as np
import pytest
from conftest import CONFIG, hex_patch, quiet_overrides, state_at

import leadercells as lc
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
