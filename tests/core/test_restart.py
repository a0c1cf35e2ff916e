"""Restart from a recorded checkpoint (issue 30, part 1): a run continued from a checkpoint equals
the straight run at every later frame, every variable and the lineage, bit for bit, across
divisions; a killed run resumes from its side file and gives the same bytes as a run never
stopped; the default run's variables do not move."""

import dataclasses

import numpy as np
import pytest
import xarray as xr

import leadercells as lc
from leadercells.core import checkpoint as ckmod
from leadercells.core import io
from leadercells.core import step as step_mod
from leadercells.core.command import run_file
from leadercells.core.restart import file_sha256, restart
from leadercells.errors import ConfigError

#: divisions every few steps (T0 2 h), checkpoints every frame (5 min), border refreshed every 7
#: steps (so that a checkpoint between refreshes must carry the loop) and density every 20
OVER = dict(T0=2.0, checkpoint_interval=5 / 60, border_interval=7)


def _straight(sector_frame="random", hours=2.0, **more):
    return lc.simulate("33kPa", seed=4, hours=hours,
                       overrides=dict(OVER, sector_frame=sector_frame, **more))


@pytest.fixture(scope="module")
def straight():
    return _straight()


def _tail(ds, at, n_cells, end=None):
    """The straight run from time ``at`` (to ``end``) h, over its first n_cells ids."""
    end = None if end is None else end + 1e-9
    s = ds.sel(time=slice(at - 1e-9, end), summary_time=slice(at - 1e-9, end))
    return s.isel(cell=slice(0, n_cells))


def assert_continues(r, ds, at):
    """Every run variable and the lineage of restart r equal the straight run's from ``at`` on,
    and r's checkpoints equal the straight run's at the same times."""
    end = float(r["time"].values[-1])
    s = _tail(ds, at, r.sizes["cell"], end)
    if end == float(ds["time"].values[-1]):
        assert r.sizes["cell"] == ds.sizes["cell"]                # the same ids were born
    names = [v for v in ds.data_vars if not v.startswith("checkpoint")]
    assert sorted(names) == sorted(v for v in r.data_vars if not v.startswith("checkpoint"))
    bad = [v for v in names if not r[v].equals(s[v])]
    assert not bad, bad
    for coord in ("time", "summary_time"):
        assert np.array_equal(r[coord].values, s[coord].values)
    times = ckmod.checkpoint_times(r)
    assert times.size and np.isin(times, ckmod.checkpoint_times(ds)).all()
    for t in times:
        a, b = ckmod.read_checkpoint(r, t), ckmod.read_checkpoint(ds, t)
        for f in ("x", "v", "eta", "ids", "parent", "birth", "sector_angle"):
            assert np.array_equal(getattr(a.state, f), getattr(b.state, f)), (t, f)
        for f in ("density", "loop", "detached"):
            assert np.array_equal(getattr(a, f), getattr(b, f)), (t, f)
        assert all(np.array_equal(a.rng[g], b.rng[g]) for g in ckmod.GENERATORS)


@pytest.mark.parametrize("at", [65 / 60, 1.0])
def test_a_restart_continues_the_straight_run_bit_for_bit(straight, at):
    """At 65 min the density (every 20 steps) and the border (every 7) are between refreshes, so
    the checkpoint's caches are read; at 60 min the border is too. Cells divide all along."""
    ck = ckmod.read_checkpoint(straight, at)
    assert straight.sizes["cell"] > ck.state.next_id > 406            # divisions before and after
    assert ck.state.n < ck.state.next_id                              # rows are not ids
    r = restart(straight, at=at, hours=2.0 - at)
    assert_continues(r, straight, at)


def test_a_restart_with_the_lab_frame_continues_too():
    ds = _straight("lab", hours=1.5)
    assert "checkpoint_sector_angle" not in ds
    assert_continues(restart(ds, at=50 / 60, hours=1.5 - 50 / 60), ds, 50 / 60)


def test_restart_from_a_file_names_its_parent_and_checks_its_hash(straight, tmp_path):
    path = tmp_path / "run.nc"
    io.write_dataset(run_file(straight), path)
    r = restart(str(path), at=1.0, hours=0.5)
    digest = file_sha256(path)
    assert r.attrs["restart_parent_sha256"] == digest and r.attrs["restart_time"] == 1.0
    assert f"--from {path}" in r.attrs["command"] and f"--sha256 {digest}" in r.attrs["command"]
    assert "--at 1 --hours 0.5" in r.attrs["command"]
    assert_continues(r, straight, 1.0)
    with pytest.raises(ConfigError, match="sha256"):
        restart(str(path), at=1.0, hours=0.5, sha256="0" * 64)
    with pytest.raises(ConfigError, match="checkpoint"):
        restart(str(path), at=1.01, hours=0.5)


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


def test_generator_words_continue_the_draws():
    from leadercells.model import streams

    g = np.random.default_rng(11)
    g.random(5)
    g.integers(0, 7, size=3, dtype=np.uint32)           # leaves a cached 32-bit half
    h = streams.generator_from_words(streams.generator_words(g))
    assert np.array_equal(g.integers(0, 2 ** 31, 9, dtype=np.uint32),
                          h.integers(0, 2 ** 31, 9, dtype=np.uint32))
    assert np.array_equal(g.standard_normal(7), h.standard_normal(7))


def test_a_checkpoint_without_its_caches_breaks_the_continuation(straight):
    """The test above can fail: dropping the density and border caches of a checkpoint between
    refreshes changes the continuation."""
    from leadercells.core.restart import continue_run, run_params_of

    ck = ckmod.read_checkpoint(straight, 65 / 60)
    p = run_params_of(straight)
    bare = dataclasses.replace(ck, density=None, loop=None, detached=None)
    r = continue_run(bare, p, "33kPa", 4, 0, 0.5, straight["parent"].values,
                     straight["birth_time"].values)
    s = _tail(straight, 65 / 60, r.sizes["cell"])
    assert not r["x"].equals(s["x"].isel(time=slice(0, r.sizes["time"])))


def test_the_command_line_restarts_and_its_command_gives_the_same_bytes(tmp_path):
    import shlex

    from leadercells.cli import main

    run = tmp_path / "run.nc"
    assert main(["simulate", "--substrate", "9.4kPa", "--seed", "2", "--hours", "2", "--out",
                 str(run), "--quiet"]) == 0
    assert not (tmp_path / ".run.nc.checkpoint.nc").exists()      # removed when done
    first = tmp_path / "r1.nc"
    assert main(["simulate", "--from", str(run), "--at", "1", "--hours", "1", "--out",
                 str(first), "--quiet"]) == 0
    cmd = shlex.split(xr.open_dataset(first).attrs["command"])
    assert cmd[:3] == ["leadercells", "simulate", "--from"] and "--sha256" in cmd
    again = tmp_path / "r2.nc"
    assert main(cmd[1:] + ["--out", str(again), "--quiet"]) == 0
    assert again.read_bytes() == first.read_bytes()
    assert_continues(xr.open_dataset(first), xr.open_dataset(run), 1.0)
    assert main(["simulate", "--from", str(run), "--at", "1", "--hours", "1", "--seed", "3",
                 "--out", str(again), "--quiet"]) == 2                # the file decides the seed
    assert main(["simulate", "--substrate", "9.4kPa", "--seed", "2", "--at", "1", "--out",
                 str(again), "--quiet"]) == 2                         # --at only with --from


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
