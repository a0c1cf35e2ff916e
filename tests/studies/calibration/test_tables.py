"""The calibration's tables (leadercells.studies.calibration.tables): the best overlay merges into
the default pipeline."""
import copy

import pandas as pd
import yaml

from leadercells.config.params import resolve_params
from leadercells.planning.experiments import experiment_runs
from leadercells.planning.validation import validate_experiments
from leadercells.studies.calibration import tables as cal_tables


def test_best_overlay_merges_into_the_default_pipeline(config):
    best = pd.Series({"trial": 7, "loss": 1.0, "claims_loss": 0.5, "distance": 1.0,
                      "best_reason": "x", "x_Fmax@33kPa": 0.1, "Fmax@33kPa": 2100.0,
                      "Fcable@33kPa": 650.0, "Fcable@21kPa": 700.0, "beta@9.4kPa": 33.0,
                      "margin_claim1_top": 0.2})
    overlay = cal_tables.best_overlay(config, best)
    assert overlay["substrates"] == {"33kPa": {"Fmax": 2100.0, "Fcable": 650.0},
                                     "21kPa": {"Fcable": 700.0}, "9.4kPa": {"beta": 33.0}}
    # the sweeps run at the calibrated 33 kPa value of what they hold fixed, as the scenes did
    assert overlay["experiments"] == {"fmax_sweep": {"set": {"Fcable": 650.0}},
                                      "fcable_sweep": {"set": {"Fmax": 2100.0}}}
    text = cal_tables.overlay_text(config, best, overlay)
    assert text.startswith("# The calibrated parameter set")
    merged = copy.deepcopy(config)
    for sub, vals in yaml.safe_load(text)["substrates"].items():
        merged["substrates"][sub].update(vals)
    for exp, blk in overlay["experiments"].items():
        merged["experiments"][exp]["set"].update(blk["set"])
    validate_experiments(merged)
    run = [r for r in experiment_runs(merged, "fmax_sweep") if r.grid["Fmax"] == 2500.0][0]
    p = resolve_params(merged, run.substrate, run.overrides)
    assert (p.Fmax, p.Fcable) == (2500.0, 650.0)
    assert [r.seed for r in experiment_runs(merged, "substrates")][:6] == list(range(6))
