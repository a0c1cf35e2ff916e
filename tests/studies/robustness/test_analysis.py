"""leadercells.studies.robustness.analysis: seed sets (disjoint, then resampled, reproducible),
the share of six-seed sets on a claim whose answer is known, the study's table and the columns
the claims table takes from it."""

import math

import numpy as np
import pandas as pd
import pytest

from leadercells.claims import verdicts as C
from leadercells.studies.robustness import analysis as R


def _cells(seeds, outlier):
    """A substrates table where 21 kPa has the most cells in every run but one: seed `outlier`,
    whose 21 kPa run has so few that the 21 kPa mean of any set holding it is the lowest."""
    rng = np.random.default_rng(0)
    rows = []
    for s in seeds:
        for sub, m in (("9.4kPa", 500.0), ("21kPa", 600.0), ("33kPa", 550.0)):
            v = -5000.0 if (sub == "21kPa" and s == outlier) else m + 5 * rng.standard_normal()
            rows.append({"substrate": sub, "seed": s, "run": f"{sub}_seed{s}", "n_cells": v})
    return pd.DataFrame(rows)


def test_seed_sets_disjoint_then_resampled_without_replacement_and_reproducible():
    sets = R.seed_sets(range(1000, 1024), 6, 50, rng_seed=3)
    disjoint = [s for k, _, s in sets if k == R.DISJOINT]
    assert disjoint == [tuple(range(1000 + 6 * i, 1006 + 6 * i)) for i in range(4)]
    drawn = [s for k, _, s in sets if k == R.RESAMPLED]
    assert len(drawn) == 50 and all(len(set(s)) == 6 and list(s) == sorted(s) for s in drawn)
    assert all(set(s) <= set(range(1000, 1024)) for s in drawn)
    assert R.seed_sets(range(1000, 1024), 6, 50, rng_seed=3) == sets
    assert R.seed_sets(range(1000, 1024), 6, 50, rng_seed=4)[4:] != sets[4:]
    assert len({s for s in drawn}) > 45                  # 134 596 possible sets: few repeats
    with pytest.raises(ValueError):
        R.seed_sets(range(4), 6, 1)


def test_share_of_six_seed_sets_on_a_claim_that_holds_in_exactly_half_of_them():
    """Claim 4 as worded (21 kPa has the highest mean cell count) holds in a set exactly when the
    set leaves out seed 100: in one of the two disjoint sets, and in half of all six-seed sets of
    the twelve (each seed is in 6 of 12 places); the resampled share counts the drawn sets."""
    seeds = list(range(100, 112))
    inp = C.ClaimInputs(substrates=_cells(seeds, outlier=100))
    sets = R.seed_sets(seeds, 6, 60, rng_seed=0)
    table = R.set_verdicts(inp, sets, claims=[4])
    assert len(table) == len(sets) and set(table["claim"]) == {4}
    got = dict(zip(table["seeds"], table["verdict"]))
    for _, _, s in sets:                                       # the known answer, set by set
        assert got[" ".join(map(str, s))] == (C.NOT if 100 in s else C.REPRODUCED)
    sh = R.shares(table)
    assert R.share_of(sh, 4, "worded", C.REPRODUCED, kind=R.DISJOINT) == 0.5
    assert R.share_of(sh, 4, "worded", C.NOT, kind=R.DISJOINT) == 0.5
    without = sum(100 not in s for k, _, s in sets if k == R.RESAMPLED) / 60
    assert R.share_of(sh, 4, "worded", C.REPRODUCED) == pytest.approx(without)
    assert abs(without - 0.5) < 4 * math.sqrt(0.25 / 60)       # draws without replacement
    assert R.share_of(sh, 4, "worded", C.PARTLY) == 0.0
    total = sh[(sh["claim"] == 4) & (sh["kind"] == R.RESAMPLED) & (sh["reading"] == "worded")]
    assert total["share"].sum() == pytest.approx(1.0) and set(total["sets"]) == {60}
    # the same with two worker processes
    pd.testing.assert_frame_equal(R.set_verdicts(inp, sets[:8], claims=[4], processes=2),
                                  table.iloc[:8])


def test_the_table_and_the_claims_tables_columns():
    seeds = list(range(100, 112))
    inp = C.ClaimInputs(substrates=_cells(seeds, outlier=100))
    out = R.run_study(inp, seeds, set_size=6, resampled=20, commit="abc1234",
                      notes={4: "a note"})
    rob = out["robustness"]
    assert list(rob.columns) == R.ROBUSTNESS_COLUMNS and list(rob["claim"]) == list(range(1, 12))
    r4 = rob.set_index("claim").loc[4]
    assert r4["verdict"] == C.NOT                   # on all 12 seeds the outlier drags 21 kPa down
    assert r4["disjoint"] == "1/2" and r4["seeds"] == "100-111" and r4["commit"] == "abc1234"
    assert r4["share"] == r4["share_worded_not_reproduced"]
    assert r4["share_worded_reproduced"] + r4["share_worded_not_reproduced"] == pytest.approx(1.0)
    assert r4["note"] == "a note" and r4["sets_resampled"] == 20 and r4["sets_disjoint"] == 2
    assert "top:21kPa>9.4kPa" in r4["effects"]
    assert rob.set_index("claim").loc[1, "settled"] == "not testable"     # no leader % column
    # the default table (its own verdicts) takes the share of ITS verdict
    assert 0 < r4["share_worded_reproduced"] < 1
    for verdict in (C.REPRODUCED, C.PARTLY):
        default = out["claims"].assign(verdict=lambda t, verdict=verdict: np.where(t["claim"] == 4, verdict,
                                                                    t["verdict"]))
        with_six = R.six_seed_columns(default, rob)
        assert list(with_six.columns) == C.CLAIM_COLUMNS + R.SIX_SEED_COLUMNS
        row = with_six.set_index("claim").loc[4]
        assert row["six_seeds"] == r4[f"share_worded_{verdict.replace(' ', '_')}"]
    assert row["six_seeds"] == 0.0 and row["six_seeds_strict"] == r4["share_strict"]
    assert row["robustness_run"] == "commit abc1234, seeds 100-111, 20 resampled sets of 6"
    # through the file, as the workflow hands it over
    none = R.six_seed_columns(default, None)
    assert none["six_seeds"].isna().all() and "no robustness run" in none["robustness_run"].iloc[0]


def test_last_robustness_reads_the_file_the_claims_rule_is_given(tmp_path):
    assert R.last_robustness(tmp_path / "robustness.csv") is None
    seeds = list(range(100, 112))
    rob = R.run_study(C.ClaimInputs(substrates=_cells(seeds, 100)), seeds, resampled=4)["robustness"]
    rob.to_csv(tmp_path / "robustness.csv", index=False)
    recs = R.last_robustness(tmp_path / "robustness.csv")
    assert len(recs) == 11 and set(recs[0]) == set(R.LAST_RUN_COLUMNS)
    table = C.evaluate(C.ClaimInputs(substrates=_cells(seeds, 100))).table
    pd.testing.assert_frame_equal(R.six_seed_columns(table, pd.DataFrame(recs)),
                                  R.six_seed_columns(table, rob), check_dtype=False)
    pd.DataFrame({"claim": [1]}).to_csv(tmp_path / "bad.csv", index=False)
    with pytest.raises(ValueError, match="not a robustness table"):
        R.last_robustness(tmp_path / "bad.csv")
