"""The interventions figure's picture and drawing: the sham's picture is the control's in every
replica (the same streams), the treated arm's changed cells are the ones it names, and the
figure draws from the study's tables."""

import numpy as np
import pandas as pd

import leadercells as lc
from leadercells.figures.leader_interventions import interventions_figure
from leadercells.studies.leaders.intervention_picture import picture_data


def test_the_picture_and_the_figure(tmp_path):
    ds = lc.simulate("33kPa", seed=2, hours=3.0, overrides={"T0": 4.0})
    sham = picture_data(ds, "r", 2.0, "sham", 0.0, 2, 30.0, 0.25, 40.0, 80.0)
    assert np.array_equal(sham["paths_control"], sham["paths_arm"])
    assert np.array_equal(sham["onset_control"], sham["onset_arm"]) and not sham["changed"].any()
    p = picture_data(ds, "r", 2.0, "order_followers", 4.0, 2, 30.0, 0.25, 40.0, 80.0)
    d = np.hypot(*(p["xy"] - p["xy"][p["target"]]).T)
    assert p["changed"].any() and (d[p["changed"]] < 100.0).all() and not p["changed"][p["target"]]
    assert p["paths_arm"].shape == (2, 7, 2) and not np.array_equal(p["paths_arm"],
                                                                   p["paths_control"])
    ceiling = pd.DataFrame([{"substrate": "33kPa", "horizon_min": 30.0, "score": s, "auc": a,
                             "auc_low": a - 0.05, "auc_high": a + 0.05, "n_runs": 1,
                             "n_frames": 1, "n_samples": 40, "replicas": 20}
                            for s, a in (("constant", 0.5), ("p_hat", 0.9), ("single:H", 0.8))])
    effects = pd.DataFrame([{"substrate": "33kPa", "arm": a, "dose": dose, "horizon_min": 30.0,
                             "delta_p": dp, "low": dp - 0.02, "high": dp + 0.02, "mde": 0.03,
                             "n_runs": 1, "n_cells": 3, "replicas": 2}
                            for a, dose, dp in (("sham", 0.0, 0.0), ("order_followers", 4.0, 0.1))])
    out = interventions_figure(ceiling, effects, p, str(tmp_path / "f.png"), 30.0, "test")
    assert out == [str(tmp_path / "f.png")] and (tmp_path / "f.png").stat().st_size > 10_000
