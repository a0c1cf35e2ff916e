"""The base layer's config handling: the packaged defaults and the one parser for numbers."""

import math
import os
import subprocess
import sys
from fractions import Fraction

import pytest
import yaml
from conftest import CONFIG

import leadercells as lc
from leadercells.config.params import default_config, load_config, parse_number, parse_set


def test_packaged_defaults_are_the_workflow_config_blocks():
    # one source of truth, two copies: config/config.yaml is the workflow's file (plus its
    # experiments and numerics), the package carries its model, substrates and analysis blocks
    shipped = default_config()
    workflow = yaml.safe_load(CONFIG.read_text())
    assert set(shipped) == {"model", "substrates", "analysis"}
    for block in shipped:
        assert shipped[block] == workflow[block], block
    assert load_config(None) == shipped
    assert lc.resolve_params(None, "33kPa") == lc.resolve_params(CONFIG, "33kPa")


def test_simulate_runs_from_a_directory_without_a_config(tmp_path):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    res = subprocess.run([sys.executable, "-m", "leadercells.cli", "simulate", "--substrate",
                          "21kPa", "--seed", "1", "--out", "run.nc", "--hours", "1/12",
                          "--set", "dt=1/24", "--quiet"],
                         cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    ds = lc.io.read_dataset(tmp_path / "run.nc")
    assert ds.attrs["substrate"] == "21kPa" and ds.attrs["seed"] == 1
    assert '"dt": 0.041666666666666664' in ds.attrs["params"]
    assert ds.time.values[-1] == pytest.approx(1 / 12)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.nc"]


@pytest.mark.parametrize("text,value", [
    (3, 3.0), (0.25, 0.25), (-2, -2.0), ("1/24", 1 / 24), (" 1 / 60 ", 1 / 60),
    ("1.5/3", 0.5), ("0/7", 0.0), ("2100", 2100.0), ("1e-3", 1e-3), ("-0.5", -0.5),
])
def test_parse_number_accepts_numbers_and_fractions(text, value):
    assert parse_number(text, "k") == value


@pytest.mark.parametrize("text", [
    True, None, [1], "", "lots", "1/0", "1/60/2", "-1/60", "1/-60", "2**3", "eval(1)", "1/x",
    "nan", "inf", float("nan"), float("inf"), "(1)/2",
])
def test_parse_number_refuses_the_rest_naming_the_key(text):
    with pytest.raises(lc.ConfigError, match=r"^where\.key: expected"):
        parse_number(text, "where.key")


def test_fractions_are_exact_quotients_not_evaluated_expressions():
    for a, b in [(1, 3), (7, 1200), (22, 7)]:
        assert parse_number(f"{a}/{b}", "k") == float(Fraction(a, b))


def test_set_takes_fractions_wherever_a_number_is_expected():
    out = parse_set(["dt=1/24", "record_interval=1/12", "Fmax=2100", "alpha=1e1"])
    assert out == {"dt": 1 / 24, "record_interval": 1 / 12, "Fmax": 2100.0, "alpha": 10.0}
    p = lc.resolve_params(None, "33kPa", out)
    assert p.dt == 1 / 24 and math.isclose(p.record_interval / p.dt, 2)
    # the config file and an experiment's set: go through the same parser
    cfg = default_config()
    cfg["model"]["dt"] = "1/120"
    assert lc.resolve_params(load_config(cfg), "33kPa").dt == 1 / 120
    for bad, key in [("dt=1/0", "dt"), ("n_cells=1/2", "n_cells"), ("Fmax=1+1", "Fmax")]:
        with pytest.raises(lc.ConfigError, match=key):
            parse_set([bad])
