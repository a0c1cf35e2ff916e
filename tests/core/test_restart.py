"""leadercells.core.restart, from a recorded checkpoint (issue 30, part 1): a run continued from a
checkpoint equals the straight run at every later frame, every variable and the lineage, bit for
bit, across divisions; a restart from a file names its parent and checks its hash; the command
line restarts. (The checkpoints and side files: tests/core/test_checkpoint.py.)"""

import dataclasses

import numpy as np
import pytest
import xarray as xr

import leadercells as lc
from leadercells.core import checkpoint as ckmod
from leadercells.core import io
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
