"""leadercells.core.checkpoint: a default run keeps its variables and gains hourly checkpoints;
a run killed (by an exception or SIGKILL) resumes from its side file with the same bytes; a side
file of another run is not resumed."""


import numpy as np
import pytest
import xarray as xr

import leadercells as lc
from leadercells.core import checkpoint as ckmod
from leadercells.core import io
from leadercells.core import step as step_mod
from leadercells.core.command import run_file

#: divisions every few steps (T0 2 h), checkpoints every frame (5 min), border refreshed every 7
#: steps (so that a checkpoint between refreshes must carry the loop) and density every 20
OVER = dict(T0=2.0, checkpoint_interval=5 / 60, border_interval=7)


class Killed(Exception):
    """The planted failure: the run dies after a given number of steps."""

REAL_STEP = step_mod.step


def _dying_step(monkeypatch, after):
    real = REAL_STEP
    calls = {"n": 0}

    def step(*args, **kwargs):
        calls["n"] += 1
        if after is not None and calls["n"] > after:
            raise Killed(f"killed after {after} steps")
        return real(*args, **kwargs)

    monkeypatch.setattr(step_mod, "step", step)
    return calls


KILLED_RUN = """
import sys
import leadercells as lc
from leadercells.core import io, step as step_mod
from leadercells.core.command import run_file
side, out = sys.argv[1], sys.argv[2]
real, calls = step_mod.step, [0]
def counted(*args, **kwargs):
    calls[0] += 1
    return real(*args, **kwargs)
step_mod.step = counted
ds = lc.simulate("33kPa", seed=7, hours=5.0, overrides={"checkpoint_interval": 0.5},
                 checkpoint_file=side, checkpoint_every_s=0.0)
io.write_dataset(run_file(ds), out)
print("steps", calls[0])
"""


def test_default_run_keeps_its_variables_and_gains_hourly_checkpoints():
    """The checkpoints read the generators' positions and copy nothing back: the variables of a
    default run equal those of the same run without checkpoints."""
    a = lc.simulate("21kPa", seed=1, hours=2.0)
    b = lc.simulate("21kPa", seed=1, hours=2.0, overrides={"checkpoint_interval": 0.0})
    assert list(ckmod.checkpoint_times(a)) == [0.0, 1.0, 2.0]
    assert "checkpoint_time" not in b.variables
    assert all(a[v].equals(b[v]) for v in b.data_vars)
    # kept at the recorded frames whose time is a multiple of the interval (5 min frames, 0.1 h)
    c = lc.simulate("21kPa", seed=1, hours=1.0, overrides={"checkpoint_interval": 0.1})
    assert np.allclose(ckmod.checkpoint_times(c), [0.0, 0.5, 1.0])


def test_a_killed_run_resumes_from_its_side_file_with_the_same_bytes(tmp_path, monkeypatch):
    over = dict(OVER, checkpoint_interval=0.5)
    side = tmp_path / ".run.nc.checkpoint.nc"
    whole = lc.simulate("33kPa", seed=5, hours=2.0, overrides=over)
    io.write_dataset(run_file(whole), tmp_path / "whole.nc")
    _dying_step(monkeypatch, 75)                     # dies at 75 min: its last checkpoint is 60
    with pytest.raises(Killed):
        lc.simulate("33kPa", seed=5, hours=2.0, overrides=over, checkpoint_file=str(side),
                    checkpoint_every_s=0.0)
    assert side.exists() and list(ckmod.checkpoint_times(xr.open_dataset(side))) == [0, .5, 1]
    calls = _dying_step(monkeypatch, None)
    again = lc.simulate("33kPa", seed=5, hours=2.0, overrides=over, checkpoint_file=str(side),
                        checkpoint_every_s=0.0)
    assert calls["n"] == 60                          # resumed at step 60, not from the seeding
    assert not side.exists()                         # removed when the run is done
    io.write_dataset(run_file(again), tmp_path / "again.nc")
    assert (tmp_path / "again.nc").read_bytes() == (tmp_path / "whole.nc").read_bytes()


def test_a_side_file_of_another_run_is_not_resumed(tmp_path, monkeypatch):
    side = tmp_path / ".x.checkpoint.nc"
    _dying_step(monkeypatch, 40)
    with pytest.raises(Killed):
        lc.simulate("33kPa", seed=5, hours=1.0, overrides=dict(OVER, checkpoint_interval=0.25),
                    checkpoint_file=str(side), checkpoint_every_s=0.0)
    calls = _dying_step(monkeypatch, None)
    lc.simulate("33kPa", seed=6, hours=1.0, overrides=dict(OVER, checkpoint_interval=0.25),
                checkpoint_file=str(side), checkpoint_every_s=0.0)
    assert calls["n"] == 60 and not side.exists()


def test_a_run_killed_by_sigkill_resumes_with_the_same_bytes(tmp_path):
    """A real kill (SIGKILL, no clean-up) while the run writes its side file every checkpoint:
    the side file is whole (atomic), and the same command resumes from it to the bytes of a run
    never stopped."""
    import os
    import signal
    import subprocess
    import sys
    import time

    env = dict(os.environ)
    side, out, whole = tmp_path / ".run.nc.checkpoint.nc", tmp_path / "run.nc", tmp_path / "w.nc"
    script = tmp_path / "run.py"
    script.write_text(KILLED_RUN)
    proc = subprocess.Popen([sys.executable, str(script), str(side), str(out)], env=env)
    try:
        t0 = time.monotonic()
        while time.monotonic() - t0 < 120:
            if side.exists():
                with xr.open_dataset(side) as ds:
                    if ckmod.checkpoint_times(ds).max() >= 1.5:
                        break
            if proc.poll() is not None:
                break
            time.sleep(0.02)
        if proc.poll() is not None:
            pytest.skip("the run finished before it could be killed")
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    finally:
        if proc.poll() is None:
            proc.kill()
    assert side.exists() and not out.exists()
    with xr.open_dataset(side) as ds:
        resumed_from = float(ckmod.checkpoint_times(ds).max())
    assert 1.5 <= resumed_from < 5.0
    again = subprocess.run([sys.executable, str(script), str(side), str(out)], env=env,
                           capture_output=True, text=True, check=True)
    assert f"steps {300 - round(resumed_from * 60)}" in again.stdout    # resumed, not redone
    assert not side.exists()
    subprocess.run([sys.executable, str(script), str(tmp_path / ".w.checkpoint.nc"), str(whole)],
                   env=env, check=True)
    assert out.read_bytes() == whole.read_bytes()
