"""The command line: a run writes one file; every bad input fails first with a named key."""

import subprocess
import sys

import pytest

import leadercells as lc
from leadercells.cli import main

from conftest import CONFIG


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "leadercells.cli", *args], capture_output=True,
                          text=True)


def test_simulate_writes_a_readable_file(tmp_path):
    out = tmp_path / "run.nc"
    code = main(["simulate", "--substrate", "33kPa", "--seed", "3", "--out", str(out),
                 "--config", str(CONFIG), "--hours", "0.25", "--set", "Fmax=2100", "--quiet"])
    assert code == 0
    ds = lc.io.read_dataset(out)
    assert '"Fmax": 2100.0' in ds.attrs["params"] and ds.attrs["seed"] == 3
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.nc"]


@pytest.mark.parametrize("args,key", [
    (["--set", "Fmaxx=3"], "Fmaxx"),
    (["--set", "Fmax=lots"], "Fmax"),
    (["--set", "dt=0"], "dt"),
    (["--set", "dt=-0.01"], "dt"),
    (["--set", "n_cells=-5"], "n_cells"),
    (["--set", "integrator=rk4"], "integrator"),
    (["--set", "bending=maybe"], "bending"),
    (["--substrate", "50kPa"], "substrate"),
    (["--config", "no/such/file.yaml"], "config"),
    (["--hours", "-1"], "hours"),
    (["--hours", "lots"], "--hours"),
    (["--set", "dt=1/0"], "dt"),
    (["--record", "0,1/0"], "--record"),
    (["--set", "record_interval=0.07"], "record_interval"),
])
def test_bad_input_fails_before_work_and_writes_nothing(tmp_path, args, key):
    out = tmp_path / "run.nc"
    base = {"--substrate": "33kPa", "--seed": "0", "--out": str(out), "--config": str(CONFIG),
            "--hours": "0.1"}
    for flag, val in zip(args[::2], args[1::2]):
        if flag != "--set":
            base[flag] = val
    argv = ["simulate"] + [s for kv in base.items() for s in kv]
    argv += [s for flag, val in zip(args[::2], args[1::2]) if flag == "--set"
             for s in (flag, val)]
    res = run_cli(*argv)
    assert res.returncode != 0
    lines = [ln for ln in res.stderr.strip().splitlines() if ln]
    assert len(lines) == 1 and key in lines[0] and "expected" in lines[0]
    assert list(tmp_path.iterdir()) == []


def test_bad_config_file_names_the_key(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(CONFIG.read_text().replace("alpha: 21.3", "alpha: fast", 1))
    res = run_cli("simulate", "--substrate", "9.4kPa", "--seed", "0", "--out",
                  str(tmp_path / "r.nc"), "--config", str(bad), "--hours", "0.1")
    assert res.returncode == 2 and "substrates.9.4kPa.alpha" in res.stderr
    assert not (tmp_path / "r.nc").exists()


def test_help_documents_every_option():
    res = run_cli("simulate", "--help")
    for opt in ("--substrate", "--seed", "--out", "--config", "--hours", "--set", "--record"):
        assert opt in res.stdout


def test_import_leadercells_is_light():
    """`import leadercells` loads neither the simulator's scipy nor pandas, xarray, statsmodels or
    matplotlib; a run brings scipy, its Dataset xarray and pandas, still no statsmodels or
    matplotlib."""
    import subprocess
    import sys

    code = ("import sys, leadercells as lc\n"
            "heavy = ('pandas', 'xarray', 'statsmodels', 'matplotlib', 'scipy', 'netCDF4')\n"
            "print(sorted(m for m in heavy if m in sys.modules))\n"
            "lc.simulate('9.4kPa', seed=0, hours=1 / 60, overrides={'n_cells': 30, 'diameter': 100.0})\n"
            "print(sorted(m for m in heavy if m in sys.modules))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    first, second = out.stdout.strip().splitlines()
    assert first == "[]"
    assert second == "['netCDF4', 'pandas', 'scipy', 'xarray']" or second == "['pandas', 'scipy', 'xarray']"
