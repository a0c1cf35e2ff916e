"""The one atomic writer (leadercells.core.io.atomic): every output whole or not at all."""

import os
import signal
import subprocess
import sys
import time

import pandas as pd
import pytest
from testkit import CONFIG

import leadercells as lc
from leadercells.core import io


def listing(folder):
    return sorted(os.listdir(folder))


def test_outputs_appear_together_with_the_umask_permissions(tmp_path):
    a, b = tmp_path / "sub" / "a.csv", tmp_path / "sub" / "b.txt"
    with io.atomic(a, b) as (ta, tb):
        assert ta.endswith(".csv") and os.path.dirname(ta) == str(a.parent)  # suffix kept
        for t in (ta, tb):
            open(t, "w").write("x")
        assert not a.exists() and not b.exists()            # nothing published mid-block
    assert listing(a.parent) == ["a.csv", "b.txt"]           # and no temporary file left
    umask = os.umask(0)
    os.umask(umask)
    assert (a.stat().st_mode & 0o777) == 0o666 & ~umask      # not mkstemp's 0600


def test_a_failing_or_incomplete_writer_leaves_the_old_file_and_no_temporary(tmp_path):
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    a.write_text("old")
    with pytest.raises(RuntimeError):
        with io.atomic(a, b) as (ta, tb):
            open(ta, "w").write("new")
            raise RuntimeError("killed")
    assert a.read_text() == "old" and listing(tmp_path) == ["a.csv"]
    with pytest.raises(FileNotFoundError, match="b.csv"):   # b never written: a is not published
        with io.atomic(a, b) as (ta, tb):
            open(ta, "w").write("new")
    assert a.read_text() == "old" and listing(tmp_path) == ["a.csv"]


def test_write_csv_and_atomic_write(tmp_path):
    df = pd.DataFrame({"x": [1.5, 2.0], "name": ["a", "b"]})
    out = io.write_csv(df, tmp_path / "t.csv")
    pd.testing.assert_frame_equal(pd.read_csv(out), df)
    assert io.atomic_write(tmp_path / "u.txt", lambda tmp: open(tmp, "w").write("u")).read_text() == "u"
    with pytest.raises(ValueError):
        io.atomic_write(tmp_path / "v.txt", lambda tmp: int("not a number"))
    assert listing(tmp_path) == ["t.csv", "u.txt"]


def test_sigterm_during_a_write_leaves_no_file_and_no_temporary(tmp_path):
    """SLURM's scancel and time limit send SIGTERM (SIGKILL only KillWait seconds later): the
    writer stops with status 143 and removes its temporary file; the old output stays whole."""
    out = tmp_path / "run.nc"
    out.write_text("old")
    ready = tmp_path / "ready"
    code = (f"from leadercells.core import io\nimport time, pathlib\n"
            f"with io.atomic({str(out)!r}) as tmp:\n"
            f"    open(tmp, 'w').write('half')\n"
            f"    pathlib.Path({str(ready)!r}).touch()\n"
            f"    time.sleep(60)\n")
    proc = subprocess.Popen([sys.executable, "-c", code])
    for _ in range(600):
        if ready.exists() or proc.poll() is not None:
            break
        time.sleep(0.05)
    assert ready.exists(), "the writer never started"
    assert [p.name for p in tmp_path.glob(".run.*.tmp.nc")]       # the temporary is there
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=30) == 128 + signal.SIGTERM
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ready", "run.nc"]
    assert out.read_text() == "old"


def test_truncated_run_file_is_one_error_naming_it(tmp_path):
    ds = lc.simulate("9.4kPa", 0, hours=0.1, config=CONFIG, record=[0.0, 0.1])
    path = lc.io.write_dataset(ds, tmp_path / "run.nc")
    whole = path.read_bytes()
    for name, data in (("cut.nc", whole[: len(whole) // 2]), ("junk.nc", b"not netcdf")):
        (tmp_path / name).write_bytes(data)
        with pytest.raises(lc.io.RunFileError) as err:
            lc.io.read_dataset(tmp_path / name)
        msg = str(err.value)
        assert "\n" not in msg and msg.startswith(str(tmp_path / name)) and "truncated" in msg
    with pytest.raises(lc.io.RunFileError, match="missing.nc"):
        lc.io.read_dataset(tmp_path / "missing.nc")
