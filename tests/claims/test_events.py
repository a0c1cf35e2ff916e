"""The event claims (leadercells.claims.events: claims 7 to 10) on hand-built per-run tables:
matched, strict, random-control and unmatched readings, and the words."""
import numpy as np
import pandas as pd
from testkit.claims import (
    SUBS,
    division_effects,
    inputs,
    onset_effects,
    per_run_table,
    regions_table,
    row,
)

from leadercells import stats
from leadercells.claims import verdicts as C


def test_event_claims_matched_strict_random_unmatched_and_the_words():
    pr = per_run_table({**onset_effects(), **division_effects()})
    v = C.evaluate(inputs(per_run=pr, regions=regions_table(), n_boot=200), claims=[8, 9, 10])
    for c in (8, 9, 10):
        r = row(v, c)
        assert r["verdict"] == r["verdict_strict"] == r["verdict_unmatched"] == C.REPRODUCED, (c, r)
    # the future leaders' excess order is the confounder's: gone against matched controls
    confounded = per_run_table({**onset_effects(order=(0.5, 0.4, 0.5), change=(0.05, 0.0, 0.05)),
                                **division_effects(before=(-0.02, 0.0, -0.02))})
    v = C.evaluate(inputs(per_run=confounded, regions=regions_table(), n_boot=200), claims=[8, 9, 10])
    for c in (9, 10):
        r = row(v, c)
        assert r["verdict_unmatched"] == C.REPRODUCED and r["verdict_strict"] != C.REPRODUCED, (c, r)
    ev8 = v.evidence[(v.evidence["claim"] == 8) & (v.evidence["part"] == "ordered")]
    assert not ev8[ev8["reading"] == C.STRICT]["holds"].any() and ev8[ev8["reading"] == C.UNMATCHED]["holds"].all()
    # density falling behind the future leader: claim 10 not reproduced in any reading
    falls = per_run_table(onset_effects(change=(-0.05, 0.0, 0.0)))
    assert set(row(C.evaluate(inputs(per_run=falls, n_boot=200), claims=[10]), 10)[
        ["verdict", "verdict_strict", "verdict_unmatched"]]) == {C.NOT}
    # ranking by region: 21 kPa lowest sheet-wide -> the ranking part fails
    bad_rank = regions_table(sheet=(0.3, 0.2, 0.4))
    ev = C.evaluate(inputs(per_run=pr, regions=bad_rank, n_boot=200), claims=[8]).evidence
    assert not ev[(ev["part"] == "ranking") & (ev["reading"] == C.WORDED)]["holds"].iloc[0]
    # no events at all: not testable
    assert row(C.evaluate(inputs(per_run=pr.iloc[:0]), claims=[9]), 9)["verdict"] == C.NOT_TESTABLE


def test_claim_9_reports_the_chance_of_a_dip_in_one_example():
    pr = per_run_table(division_effects())
    v = C.evaluate(inputs(per_run=pr, n_boot=100), claims=[9])
    chance = v.evidence[v.evidence["part"].str.startswith("example_dip")]
    assert len(chance) == 6
    np.testing.assert_allclose(chance["estimate"], 0.2, atol=0.01)
    np.testing.assert_allclose(chance["reference"], 0.1, atol=0.01)       # the matched controls
    assert "dip at every lag before" in row(v, 9)["detail"]


def test_claim_7_per_run_tortuosity_and_border_origin():
    rows = []
    for s, tort in zip(SUBS, (1.2, 2.0, 1.2)):
        for run in range(6):
            for k in range(4):
                rows.append(dict(substrate=s, run=f"{s}_{run}", seed=run,
                                 tortuosity=tort + 0.01 * k + 0.02 * run,
                                 origin="border" if k < 3 else "interior"))
    on = pd.DataFrame(rows)
    assert row(C.evaluate(inputs(onsets=on), claims=[7]), 7)["verdict_strict"] == C.REPRODUCED
    r = row(C.evaluate(inputs(onsets=on.assign(origin="interior")), claims=[7]), 7)
    assert (r["verdict"], r["verdict_strict"]) == (C.PARTLY, C.PARTLY)
    # the one-sample test is stats.one_sample on the per-run fractions (0.75 +- a little)
    on.loc[(on["run"] == "9.4kPa_0") & (on.index % 4 == 3), "origin"] = "border"
    frac = on.groupby("run")["origin"].apply(lambda o: np.mean(o == "border"))
    ev = C.evaluate(inputs(onsets=on), claims=[7]).evidence.set_index(["part", "reading"])
    assert ev.loc[("border", C.STRICT), "p"] == stats.one_sample(frac.to_numpy(), 0.5, "greater")["p"]
