"""leadercells.core.command: the command a run file records makes the same bytes again (from
another directory) and names every parameter that differs from the shipped ones."""

import subprocess
import sys

from testkit import CONFIG

import leadercells as lc
from leadercells.cli import main
from leadercells.config.params import resolve_params


def test_a_run_file_records_the_command_that_makes_it_again_byte_for_byte(tmp_path):
    first = tmp_path / "first.nc"
    assert main(["simulate", "--substrate", "21kPa", "--seed", "2", "--out", str(first),
                 "--hours", "0.25", "--set", "Fmax=2100", "--set", "n_cells=90",
                 "--set", "diameter=170", "--record", "0,1/12,0.25", "--stream", "7", "--quiet"]) == 0
    ds = lc.io.read_dataset(first)
    command = ds.attrs["command"]
    assert command.startswith("leadercells simulate --substrate 21kPa --seed 2 --hours 0.25")
    assert "--set Fmax=2100" in command and "--stream 7" in command and "--record 0," in command
    assert "wall_time_s" not in ds.attrs and not any(k.startswith("cost_") for k in ds.attrs)
    # the recorded command, run from another directory, writes the same bytes
    import shlex
    again = tmp_path / "sub" / "again.nc"
    again.parent.mkdir()
    res = subprocess.run([sys.executable, "-m", "leadercells.cli", *shlex.split(command)[1:],
                          "--out", str(again), "--quiet"], capture_output=True, text=True,
                         cwd=again.parent)
    assert res.returncode == 0, res.stderr
    assert again.read_bytes() == first.read_bytes()


def test_the_command_names_every_parameter_that_differs_from_the_shipped_ones(tmp_path):
    import yaml

    cfg = yaml.safe_load(CONFIG.read_text())
    cfg["model"]["r_cut"] = 40.0                      # an edited checkout config
    cfg["substrates"]["33kPa"]["U3"] = 1.0
    path = tmp_path / "edited.yaml"
    path.write_text(yaml.safe_dump(cfg))
    ds = lc.simulate("33kPa", 0, hours=0.05, config=str(path), record=[0.0, 0.05],
                     overrides={"n_cells": 60, "diameter": 130.0})
    command = ds.attrs["command"]
    for part in ("--set U3=1", "--set r_cut=40", "--set n_cells=60", "--set diameter=130"):
        assert part in command
    assert "--config" not in command and "--stream" not in command
    # what the command resolves to is the run's parameters
    import shlex

    from leadercells.config.params import parse_set
    argv = shlex.split(command)
    sets = parse_set([argv[i + 1] for i, a in enumerate(argv) if a == "--set"])
    assert resolve_params(None, "33kPa", sets).to_json() == ds.attrs["params"]
