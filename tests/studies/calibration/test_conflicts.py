"""The claims that conflict (leadercells.studies.calibration.conflicts): trials holding both."""
import pandas as pd


def test_conflicts_count_the_trials_that_hold_both_claims():
    from leadercells.studies.calibration.conflicts import conflicts

    t = pd.DataFrame({"trial": [0, 1, 2], "state": "COMPLETE", "loss": [3.0, 1.0, 2.0],
                      "margin_claim1_top": [0.5, 0.5, -1], "margin_claim1_similar": [0.1, -0.1, 1],
                      "margin_claim6_flat": [0.2, 0.3, 0.4],
                      "estimate_claim1_top": [1, 1, 1], "estimate_claim1_similar": [1, 1, 1],
                      "estimate_claim6_flat": [1, -1, 1]})
    c = conflicts(t, claims=(1, 6)).set_index("reading")
    assert c.loc["interval", "n_both"] == 1 and c.loc["interval", "best_trial"] == 0  # both parts of 1
    assert c.loc["estimate", "n_both"] == 2 and c.loc["estimate", "best_trial"] == 2  # smaller loss
