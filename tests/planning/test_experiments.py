"""leadercells.planning.experiments: fanning experiment blocks out into runs (the checks of bad
blocks: test_validation.py)."""

from __future__ import annotations

import copy
import dataclasses
from pathlib import Path

import pytest
import yaml
from testkit.planning import BETA, bad, with_block

from leadercells.planning.experiments import (
    expand_experiments,
    experiment_runs,
    find_run,
    format_level,
    group_column,
    level_label,
    meta_columns,
    record_frames,
    run_fingerprint,
    run_meta,
    run_stream,
    snapshot_times,
    stats_block,
)
from leadercells.planning.validation import validate_experiments

ROOT = next(p for p in Path(__file__).resolve().parents if (p / "pyproject.toml").is_file())


# --- expansion ---------------------------------------------------------------------------------

def test_default_config_expands_to_132_runs(config):
    runs = expand_experiments(config)
    counts = {e: sum(r.experiment == e for r in runs) for e in config["experiments"]}
    assert counts == {"substrates": 18, "fmax_sweep": 60, "fcable_sweep": 54}
    assert len({r.path for r in runs}) == 132


def test_names_and_paths_say_their_parameters(config):
    run = find_run(config, "fmax_sweep", "33kPa_Fmax-2100_seed3")
    assert (run.substrate, run.seed, run.grid) == ("33kPa", 3, {"Fmax": 2100.0})
    assert run.overrides == {"Fcable": 800.0, "dt": "1/24", "border_interval": 2, "density_interval": 8,
                             "Fmax": 2100.0}  # set: merged with grid
    assert run.path == "results/fmax_sweep/runs/33kPa_Fmax-2100_seed3.nc"
    assert (run.hours, run.record) == (16.0, "snapshots")

    subs = experiment_runs(config, "substrates")
    assert [r.name for r in subs[:2]] == ["9.4kPa_seed0", "9.4kPa_seed1"]
    assert subs[-1].name == "33kPa_seed5"
    assert all(r.grid == {} and r.overrides == {} and r.record == "full" for r in subs)


def test_seeds_run_from_zero(config):
    seeds = [r.seed for r in experiment_runs(config, "fcable_sweep") if r.grid["Fcable"] == 300.0]
    assert seeds == [0, 1, 2, 3, 4, 5]


@pytest.mark.parametrize("value, text", [
    (2100.0, "2100"), (2100, "2100"), (0.5, "0.5"), (1e-05, "1e-05"), (-1, "-1"),
    (0.016666666666666666, "0.016666666666666666"), (True, "true"), ("delaunay", "delaunay"),
])
def test_levels_format_without_float_noise(value, text):
    assert format_level(value) == text


def test_grid_is_a_cartesian_product(config):
    cfg = with_block(config, "both", {
        "substrate": ["21kPa", "33kPa"], "seeds": 2, "hours": 16.0, "record": "snapshots",
        "set": {"beta": 40.0}, "grid": {"Fmax": [1600.0, 1900.0, 2200.0], "Fcable": [100, 900]}})
    runs = expand_experiments(cfg)
    assert len(runs) == 2 * 3 * 2 * 2
    assert len({r.name for r in runs}) == len(runs)
    combos = {(r.substrate, r.grid["Fmax"], r.grid["Fcable"]) for r in runs}
    assert len(combos) == 12
    first = runs[0]
    assert first.name == "21kPa_Fmax-1600_Fcable-100_seed0"
    assert first.overrides == {"beta": 40.0, "Fmax": 1600.0, "Fcable": 100}
    # several factors vary: one combined level label to group by
    assert group_column(cfg, "both") == "level"
    assert level_label(first, cfg) == "21kPa, Fmax=1600, Fcable=100"
    assert meta_columns(cfg, "both") == ["experiment", "substrate", "seed", "run", "Fmax",
                                         "Fcable", "level"]
    assert run_meta(first, cfg)["level"] == "21kPa, Fmax=1600, Fcable=100"


def test_group_column(config):
    assert group_column(config, "substrates") == "substrate"
    assert group_column(config, "fmax_sweep") == "Fmax"
    assert group_column(config, "fcable_sweep") == "Fcable"
    one = with_block(config, "one", {"substrate": "33kPa", "seeds": 3, "hours": 16, "record": "full"})
    assert group_column(one, "one") == "substrate"
    two = with_block(config, "two", {"substrate": "33kPa", "seeds": 3, "hours": 16,
                                     "record": "full", "grid": {"beta": [30, 50], "tau": [1, 2]}})
    assert group_column(two, "two") == "level"


def test_summary_labels(config):
    run = find_run(config, "fmax_sweep", "33kPa_Fmax-1600_seed0")
    assert run_meta(run, config) == {"experiment": "fmax_sweep", "substrate": "33kPa", "seed": 0,
                                     "run": "33kPa_Fmax-1600_seed0", "Fmax": 1600.0}
    assert meta_columns(config, "fmax_sweep") == list(run_meta(run, config))


def test_snapshot_frames(config):
    assert snapshot_times(config, 16.0) == pytest.approx([0.0, 16.0 - 1 / 6, 16.0])
    assert snapshot_times(config, 20.0) == pytest.approx([0.0, 16.0 - 1 / 6, 16.0, 20.0])
    snap = find_run(config, "fmax_sweep", "33kPa_Fmax-1600_seed0")
    assert record_frames(snap, config) == snapshot_times(config, 16.0)
    assert record_frames(find_run(config, "substrates", "21kPa_seed0"), config) == "full"


def test_fingerprint_changes_only_with_what_decides_the_run(config):
    run = find_run(config, "fmax_sweep", "33kPa_Fmax-1600_seed0")
    before = run_fingerprint(run, config)
    other = copy.deepcopy(config)
    other["substrates"]["9.4kPa"]["beta"] = 99.0  # another substrate
    assert run_fingerprint(run, other) == before
    other["substrates"]["33kPa"]["beta"] = 99.0
    assert run_fingerprint(run, other) != before


def test_run_is_frozen_and_hashable(config):
    run = expand_experiments(config)[0]
    with pytest.raises(dataclasses.FrozenInstanceError):
        run.seed = 7
    assert len({run, run}) == 1


def test_find_run_unknown_name(config):
    with pytest.raises(KeyError, match="no run named"):
        find_run(config, "fmax_sweep", "33kPa_Fmax-9999_seed0")


def test_an_added_block_needs_no_code(config):
    cfg = copy.deepcopy(config)
    cfg["experiments"]["beta_21kPa"] = BETA
    validate_experiments(cfg)
    runs = experiment_runs(cfg, "beta_21kPa")
    assert len(runs) == 18 and len(expand_experiments(cfg)) == 150
    assert runs[0].name == "21kPa_beta-20_seed0" and runs[-1].name == "21kPa_beta-40_seed5"
    assert group_column(cfg, "beta_21kPa") == "beta"


# --- the config's documentation and schema keep up with the parameters -------------------------

def test_schema_and_readme_cover_every_parameter():
    from leadercells.config.params import MODEL_KEYS, SUBSTRATE_KEYS

    schema = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
    defs = schema["$defs"]
    assert set(defs["substrate_keys"]["properties"]) == set(SUBSTRATE_KEYS)
    assert set(defs["model_keys"]["properties"]) | set(SUBSTRATE_KEYS) == set(MODEL_KEYS)
    readme = (ROOT / "config" / "README.md").read_text()
    analysis = schema["properties"]["analysis"]["properties"]
    keys = (set(MODEL_KEYS) | set(analysis) | set(analysis["events"]["properties"])
            | set(defs["experiment"]["properties"]))
    missing = sorted(k for k in keys if f"| `{k}` |" not in readme)
    assert not missing, f"config/README.md does not document {missing}"


def test_shipped_config_matches_the_schema(config):
    import jsonschema

    schema = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
    jsonschema.Draft202012Validator(schema).validate(config)
    tiny = yaml.safe_load((ROOT / "tests" / "data" / "tiny_config.yaml").read_text())
    assert set(tiny["experiments"]) == set(config["experiments"]), \
        "tests/data/tiny_config.yaml should have a tiny version of every default experiment"


def _readme_rows(readme: str) -> dict[str, list[str]]:
    rows = {}
    for line in readme.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 3 and cells[0].startswith("`") and cells[0].endswith("`"):
            rows.setdefault(cells[0].strip("`"), cells[1:])
    return rows


def _documented(cell: str):
    return yaml.safe_load(cell.split(" (")[0].replace("`", ""))


def test_readme_defaults_are_the_shipped_values(config):
    rows = _readme_rows((ROOT / "config" / "README.md").read_text())
    analysis = {k: v for k, v in config["analysis"].items() if k != "events"}
    for key, value in {**config["model"], **analysis, **config["analysis"]["events"]}.items():
        assert _documented(rows[key][1]) == value, f"config/README.md: default of {key}"
    substrates = list(config["substrates"])  # the table's columns, in this order
    for key in config["substrates"][substrates[0]]:
        documented = [_documented(c) for c in rows[key][1:1 + len(substrates)]]
        assert documented == [config["substrates"][s][key] for s in substrates], \
            f"config/README.md: substrate values of {key}"


# --- random streams ------------------------------------------------------------------------------

def test_every_grid_point_has_its_own_stream_and_seeds_share_it(config):
    runs = experiment_runs(config, "fmax_sweep")
    by_level = {}
    for run in runs:
        by_level.setdefault(run.grid["Fmax"], set()).add(run.stream)
    assert all(len(s) == 1 for s in by_level.values())           # one stream per grid point
    streams = [s.pop() for s in by_level.values()]
    assert len(set(streams)) == len(streams) == 10 and 0 not in streams
    assert run_stream({"Fmax": 1900.0}) == run_stream({"Fmax": 1900}) == \
        __import__("zlib").crc32(b"Fmax=1900")
    # the substrates block has no grid: stream 0, the runs told apart by substrate and seed
    assert {r.stream for r in experiment_runs(config, "substrates")} == {0}


def test_stream_is_a_function_of_the_grid_point_only(config):
    cfg = copy.deepcopy(config)
    cfg["experiments"]["fmax_sweep"]["grid"]["Fmax"] = [2500.0, 1600.0, 3000.0]  # reordered, one more
    old = {r.name: r.stream for r in experiment_runs(config, "fmax_sweep")}
    for run in experiment_runs(cfg, "fmax_sweep"):
        if run.name in old:
            assert run.stream == old[run.name]
    two = {"Fmax": 1900.0, "Fcable": 800.0}
    assert run_stream(two) == run_stream(dict(reversed(list(two.items()))))
    assert run_stream(two) != run_stream({"Fmax": 1900.0})


def test_common_random_numbers_share_stream_zero_and_block_the_stats(config):
    cfg = copy.deepcopy(config)
    cfg["experiments"]["fmax_sweep"]["common_random_numbers"] = True
    validate_experiments(cfg)
    assert {r.stream for r in experiment_runs(cfg, "fmax_sweep")} == {0}
    assert stats_block(cfg, "fmax_sweep") == "seed" and stats_block(config, "fmax_sweep") is None
    run = find_run(cfg, "fmax_sweep", "33kPa_Fmax-1600_seed0")
    assert run_fingerprint(run, cfg) != run_fingerprint(find_run(config, "fmax_sweep", run.name),
                                                        config)           # the option reruns
    bad(config, r"experiments\.beta_21kPa\.common_random_numbers: expected true or false, got 'yes' \(str\)$",
        common_random_numbers="yes")


def test_scheme_names_are_written_once():
    """The schema, the parameter choices, the numerics study and the figures' colours all list
    the integrators of leadercells.core.integrators.SCHEMES."""
    from leadercells.config import params
    from leadercells.core import integrators
    from leadercells.figures import numerics as fig
    from leadercells.studies import numerics

    schema = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
    names = list(integrators.SCHEMES)
    assert schema["$defs"]["scheme"]["enum"] == names
    assert schema["$defs"]["model_keys"]["properties"]["integrator"]["$ref"] == "#/$defs/scheme"
    assert list(params._CHOICES["integrator"]) == names == list(numerics.SCHEMES)
    assert list(fig.SCHEME_COLORS) == names and list(fig.SCHEME_LABELS) == names
