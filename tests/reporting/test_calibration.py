"""The calibration's and the held-out looks' generated tables (leadercells.reporting.calibration)
on small known tables: roles, the held / means only / not held reading, the looks counted."""

import pandas as pd

from leadercells.reporting import calibration as RC


def races():
    base = {"n_seeds": 24, "seeds": "10004-10027", "level": 1, "feasible": True, "loss": 1.0}
    return pd.DataFrame([
        {**base, "trial": 5, "table2": False, "reference": False, "held": 2,
         "margin_a": 0.2, "estimate_a": 0.7, "margin_b": 0.1, "estimate_b": 0.6},
        {**base, "trial": 1, "table2": False, "reference": True, "held": 1,
         "margin_a": 0.3, "estimate_a": 0.8, "margin_b": -0.3, "estimate_b": 0.2},
        {**base, "trial": 0, "table2": True, "reference": True, "held": 0, "feasible": False,
         "margin_a": -1.0, "estimate_a": -0.5, "margin_b": -0.6, "estimate_b": -0.1}])


def test_race_and_winner_tables_name_roles_and_how_each_part_holds():
    md = RC.race_markdown(races())
    assert "| 1 | 10004-10027 | 5 | candidate | 2 of 2 | yes | +0.20 | +0.10 |" in md
    assert "| 1 | 10004-10027 | 1 | start | 1 of 2 |" in md and "| 0 | Table 2 | 0 of 2 | no |" in md
    trials = pd.DataFrame({"trial": [0, 1, 5], "best": [False, False, True]})
    means = pd.DataFrame({"trial": [5, 5], "level": [1, 1], "substrate": ["9.4kPa", "21kPa"],
                          "leader_pct_border": [8.0, 12.0]})
    md = RC.winner_markdown(trials, races(), means)
    assert "| 5 (chosen) | candidate | +0.70 (+0.20, held) | +0.60 (+0.10, held) |" in md
    assert "+0.20 (-0.30, means only)" in md and "-0.50 (-1.00, not held)" in md
    assert "| 5 | 8.0 / 12.0 |" in md


def test_the_final_looks_table_counts_the_looks_of_its_set():
    rob = pd.DataFrame({"claim": [1, 2], "verdict": ["partly", "reproduced"],
                        "verdict_strict": ["partly", "partly"], "seeds": ["2000-2023"] * 2,
                        "n_seeds": [24, 24]})
    ledger = pd.DataFrame({"date": ["d1", "d2", "d3"], "commit": ["a", "b", "c"],
                           "tree": ["dirty", "clean", "clean"], "parameter_set": ["p", "p", "q"],
                           "study": ["robustness_calibrated"] * 3,
                           "seeds": ["1000-1023", "2000-2023", "1000-1023"], "n_seeds": ["24"] * 3,
                           "kind": ["look", "final", "look"], "verdicts": ["x"] * 3,
                           "source": ["backfilled", "run", "run"], "note": [""] * 3})
    md = RC.final_short_markdown(rob, ledger)
    assert "| 1 | partly | partly |" in md
    assert ("the final look (docs/heldout_ledger.csv row 2, d2, commit b, clean tree); looks at "
            "these seeds: 1; looks at held-out seeds by this parameter set (p): 2.") in md
    assert "p on 1000-1023: 1; p on 2000-2023: 1; q on 1000-1023: 1." in RC.ledger_markdown(ledger)
