"""The command line: a run writes one file; every bad input fails first with a named key."""

import subprocess
import sys

import pytest
from testkit import CONFIG

import leadercells as lc
from leadercells.cli import main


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


def test_a_grid_run_of_the_pipeline_is_reproduced_by_experiment_point_and_seed(tmp_path):
    """The workflow's simulate script and `--experiment fmax_sweep --point Fmax=2100 --seed 1`
    write the same bytes, without anyone giving the stream; so does the command the file records."""
    import shlex

    import yaml

    from leadercells.core.command import run_file
    from leadercells.planning.experiments import find_run, record_frames

    cfg = yaml.safe_load(CONFIG.read_text())
    cfg["experiments"]["fmax_sweep"]["hours"] = 16.0
    cfg["substrates"]["33kPa"].update(n_cells=60, diameter=130.0)    # a small disc: fast
    cfg["analysis"]["measure_time"] = 0.25                             # snapshots at 0, 1/12, 1/4 h
    cfg["experiments"] = {"fmax_sweep": {**cfg["experiments"]["fmax_sweep"], "hours": 0.5}}
    conf = tmp_path / "config" / "config.yaml"
    conf.parent.mkdir()
    conf.write_text(yaml.safe_dump(cfg))
    run = find_run(cfg, "fmax_sweep", "33kPa_Fmax-2100_seed1")
    assert run.stream != 0
    # as the workflow's simulate rule writes it (workflow/scripts/simulate.py)
    pipeline = tmp_path / "pipeline.nc"
    ds = lc.simulate(substrate=run.substrate, seed=run.seed, hours=run.hours, config=cfg,
                     overrides=run.overrides, record=record_frames(run, cfg), stream=run.stream)
    lc.io.write_dataset(run_file(ds), pipeline)
    by_point = tmp_path / "by_point.nc"
    res = subprocess.run([sys.executable, "-m", "leadercells.cli", "simulate", "--experiment",
                          "fmax_sweep", "--point", "Fmax=2100", "--seed", "1", "--out",
                          str(by_point)], capture_output=True, text=True, cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    assert by_point.read_bytes() == pipeline.read_bytes()
    assert res.stdout.strip() == f"{ds.attrs['command']} --out {by_point}"     # the CLI prints it
    by_command = tmp_path / "by_command.nc"
    argv = shlex.split(ds.attrs["command"])[1:] + ["--out", str(by_command), "--quiet"]
    assert f"--stream {run.stream}" in ds.attrs["command"]
    assert main(argv) == 0
    assert by_command.read_bytes() == pipeline.read_bytes()


@pytest.mark.parametrize("args,match", [
    (["--point", "Fmax=2150"], "no run at Fmax=2150"),
    (["--point", "Fcable=800"], "'Fcable' is not a grid key"),
    ([], "needs Fmax=LEVEL"),
    (["--point", "Fmax=2100", "--hours", "3"], "--hours: not with --experiment"),
])
def test_experiment_runs_are_found_or_refused_by_name(tmp_path, args, match):
    res = run_cli("simulate", "--experiment", "fmax_sweep", "--seed", "1", "--config", str(CONFIG),
                  "--out", str(tmp_path / "r.nc"), *args)
    assert res.returncode == 2 and match in res.stderr, res.stderr
    assert list(tmp_path.iterdir()) == []


def test_record_snapshots_is_accepted(tmp_path):
    out = tmp_path / "r.nc"
    assert main(["simulate", "--substrate", "33kPa", "--seed", "0", "--out", str(out), "--hours",
                 "16", "--record", "snapshots", "--set", "n_cells=40", "--set", "diameter=110",
                 "--quiet"]) == 0
    ds = lc.io.read_dataset(out)
    from leadercells.config.params import default_config
    from leadercells.planning.experiments import snapshot_times
    assert list(ds["time"].values) == pytest.approx(snapshot_times(default_config(), 16.0))
    assert ds.attrs["record"] == "snapshots"
