"""The variant study's config: its (choice, scene) experiments and the errors on bad input."""
import copy

import pytest
import yaml
from conftest import CONFIG

from leadercells import ConfigError
from leadercells.planning.experiments import experiment_runs, find_run, run_meta
from leadercells.studies.variants import validate_variants, variant_experiment, variant_experiments


@pytest.fixture
def config():
    return yaml.safe_load(CONFIG.read_text())


def test_pairs_are_experiments(config):
    names = variant_experiments(config)
    study = config["variants"]
    assert len(names) == len(study["choices"]) * len(study["scenes"])
    runs = experiment_runs(config, variant_experiment("cable_inward", "fmax"))
    # scene grid x seeds, the choice merged into set:
    assert len(runs) == 2 * study["seeds"]
    assert all(r.overrides["cable_direction"] == "inward" and r.overrides["Fcable"] == 800.0 for r in runs)
    assert {r.overrides["Fmax"] for r in runs} == {1600.0, 2500.0}
    assert runs[0].path.startswith("results/variants/cable_inward/fmax/runs/")
    r = find_run(config, "variants/cable_inward/fmax", runs[-1].name)
    assert r == runs[-1]
    assert run_meta(r, config)["Fmax"] == 2500.0
    # the default choice runs the config as it is, with the study's own set: (its time step)
    d = experiment_runs(config, variant_experiment("default", "substrates"))
    assert all(r.overrides == dict(study.get("set") or {}) for r in d) and len(d) == 3 * study["seeds"]


def test_default_config_validates(config):
    validate_variants(config)


@pytest.mark.parametrize("change, message", [
    (lambda v: v.update(bogus=1), "variants.bogus: unknown key"),
    (lambda v: v["choices"].update(bad={"Fmax": 1700.0}), "variants.choices.bad.Fmax: 'Fmax' is a grid key"),
    (lambda v: v["choices"].update(bad={"no_such_knob": 1}), "variants (choice bad, scene substrates).set.no_such_knob"),
    (lambda v: v["choices"].update(bad={"curvature_stencil": "two"}), "curvature_stencil"),
    (lambda v: v["scenes"].pop("fcable"), "variants.scenes.fcable: missing"),
    (lambda v: v["choices"].update({"a/b": {}}), "variants.choices.a/b: the name must match"),
    (lambda v: v.update(score={"max_psi": 1}), "variants.score.max_psi: unknown key"),
])
def test_bad_variants_are_refused(config, change, message):
    cfg = copy.deepcopy(config)
    change(cfg["variants"])
    with pytest.raises(ConfigError, match=message.replace("(", r"\(").replace(")", r"\)").replace(".", r"\.")):
        validate_variants(cfg)
