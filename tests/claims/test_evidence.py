"""The evidence rows and the verdict they give (leadercells.claims.evidence): not testable from
nothing, and a verdict that rests on a p next to alpha says so."""
import numpy as np
import pytest
from testkit.claims import SUBS, inputs, row, substrates_table, sweep

from leadercells.claims import verdicts as C
from leadercells.claims.variant_scores import variant_scores


def test_no_verdict_from_nothing():
    """No leader anywhere: every claim about leader % is not testable, and scores nothing."""
    zero = substrates_table({"leader_pct_border": {s: 0.0 for s in SUBS},
                             "normalised_area": {"9.4kPa": 2.0, "21kPa": 2.0, "33kPa": 2.8}}, sd=0.0)
    fm = sweep("Fmax", [1600.0, 2500.0], [0.0, 0.0], [2.4, 3.1], sd=0.0)
    fc = sweep("Fcable", [100.0, 900.0], [0.0, 0.0], [2.0, 2.0], sd=0.0)
    v = C.evaluate(inputs(substrates=zero, fmax=fm, fcable=fc), claims=[1, 5, 6])
    for c in (1, 5, 6):
        assert row(v, c)["verdict"] == row(v, c)["verdict_strict"] == C.NOT_TESTABLE, c
        assert "constant" in row(v, c)["note"]
    scores = variant_scores({"none": {"substrates": zero, "fmax": fm, "fcable": fc}}, {"none": {}})
    assert all(scores.loc[0, f"claim{c}"] == C.NOT_TESTABLE for c in (1, 3, 4, 5, 6))   # 3, 4: no columns
    assert scores.loc[0, "not_testable"] == 5
    assert scores.loc[0, "score"] == {C.REPRODUCED: 1.0, C.PARTLY: 0.5}[scores.loc[0, "claim2"]]
    assert C.verdict([C.part_row(1, "a", C.WORDED, "", None)]) == C.NOT_TESTABLE
    # a missing experiment says so
    r = row(C.evaluate(inputs(substrates=zero, missing={"fcable": "the config has no fcable_sweep "
                                                        "experiment"}), claims=[6]), 6)
    assert r["verdict"] == C.NOT_TESTABLE and "fcable_sweep" in r["note"]


def test_a_verdict_that_rests_on_a_p_next_to_alpha_says_so():
    subs = substrates_table({"leader_pct_border": {"9.4kPa": 4.0, "21kPa": 9.0, "33kPa": 4.0}}, sd=0.3)
    for shift in np.linspace(0.0, 3.0, 61):
        fc = sweep("Fcable", [100.0, 900.0], [5.0, 5.0 + shift], [2.0, 2.0], sd=1.5)
        r = row(C.evaluate(inputs(substrates=subs, fcable=fc), claims=[6]), 6)
        if 0.025 <= r["p"] <= 0.1:
            assert "rests on p" in r["note"], r
            break
    else:
        pytest.fail("no sweep gave a p next to alpha")
