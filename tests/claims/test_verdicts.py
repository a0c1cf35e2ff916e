"""The claims on hand-built tables with known verdicts, both readings, the statistics they share with
stats.csv, 'not testable', and evaluation on subsets of seeds."""
import numpy as np
import pandas as pd
import pytest
from testkit.claims import (
    division_effects,
    inputs,
    onset_effects,
    per_run_table,
    regions_table,
    row,
    substrates_table,
    sweep,
)

from leadercells import stats
from leadercells.claims import verdicts as C


def test_claim_1_as_worded_and_strict():
    good = substrates_table({"leader_pct_border": {"9.4kPa": 4.0, "21kPa": 9.0, "33kPa": 4.0}}, sd=0.3)
    r = row(C.evaluate(inputs(substrates=good), claims=[1]), 1)
    assert (r["verdict"], r["verdict_strict"]) == (C.REPRODUCED, C.REPRODUCED)
    # 21 kPa on top but 9.4 and 33 kPa clearly different: one of two parts either way
    split = substrates_table({"leader_pct_border": {"9.4kPa": 2.0, "21kPa": 9.0, "33kPa": 5.0}}, sd=0.3)
    r = row(C.evaluate(inputs(substrates=split), claims=[1]), 1)
    assert (r["verdict"], r["verdict_strict"]) == (C.PARTLY, C.PARTLY)
    wrong = substrates_table({"leader_pct_border": {"9.4kPa": 9.0, "21kPa": 6.0, "33kPa": 3.0}}, sd=0.3)
    assert row(C.evaluate(inputs(substrates=wrong), claims=[1]), 1)["verdict_strict"] == C.NOT


def test_a_similar_pair_that_is_only_noisy_is_similar_as_worded_but_not_strictly():
    """The words ("do not differ significantly") hold for any test that does not reject; the strict
    reading needs the test to have been able to see the claim's own effect."""
    noisy = substrates_table({"leader_pct_border": {"9.4kPa": 4.0, "21kPa": 30.0, "33kPa": 4.0}},
                             sd=12.0, n=3)
    v = C.evaluate(inputs(substrates=noisy), claims=[1])
    ev = v.evidence.set_index(["part", "reading"])
    sim = ev.loc[("similar", C.STRICT)]
    assert sim["p"] >= 0.05 and ev.loc[("similar", C.WORDED), "holds"]
    assert sim["min_detectable"] > sim["reference"] and not sim["holds"]
    # the same design with little noise: now the pair is powered and similar strictly too
    quiet = substrates_table({"leader_pct_border": {"9.4kPa": 4.0, "21kPa": 30.0, "33kPa": 4.0}},
                             sd=1.0, n=3)
    assert C.evaluate(inputs(substrates=quiet), claims=[1]).evidence.set_index(
        ["part", "reading"]).loc[("similar", C.STRICT), "holds"]


def test_claim_3_order_as_worded_significance_strictly():
    t = substrates_table({"radial_velocity": {"9.4kPa": 1.0, "21kPa": 2.0, "33kPa": 4.0},
                          "piv_velocity": {"9.4kPa": 2.0, "21kPa": 3.0, "33kPa": 5.0},
                          "n_cells": {"9.4kPa": 500, "21kPa": 700, "33kPa": 600}}, sd=0.2)
    v = C.evaluate(inputs(substrates=t), claims=[3, 4])
    assert row(v, 3)["verdict"] == row(v, 3)["verdict_strict"] == C.REPRODUCED
    assert row(v, 4)["verdict"] == row(v, 4)["verdict_strict"] == C.REPRODUCED
    # the paper's case: 33 kPa highest by a hair over 21 kPa (not significantly)
    close = t.assign(piv_velocity=t["piv_velocity"].where(t.substrate != "33kPa", t["piv_velocity"] - 1.95))
    r = row(C.evaluate(inputs(substrates=close), claims=[3]), 3)
    assert (r["verdict"], r["verdict_strict"]) == (C.REPRODUCED, C.PARTLY)
    t3 = t.assign(n_cells=t["n_cells"].where(t.substrate != "33kPa", 900))
    assert row(C.evaluate(inputs(substrates=t3), claims=[4]), 4)["verdict"] == C.NOT


def test_claims_5_and_6_power_and_detachment():
    subs = substrates_table({"leader_pct_border": {"9.4kPa": 4.0, "21kPa": 9.0, "33kPa": 4.0}}, sd=0.3)
    fm = sweep("Fmax", [1600.0, 2500.0], [5.0, 5.2], [2.4, 3.1])
    fc = sweep("Fcable", [100.0, 900.0], [5.0, 5.0], [2.0, 2.0])
    v = C.evaluate(inputs(substrates=subs, fmax=fm, fcable=fc), claims=[5, 6])
    assert row(v, 5)["verdict"] == C.REPRODUCED and row(v, 6)["verdict_strict"] == C.REPRODUCED
    ev5 = v.evidence[v.evidence["claim"] == 5].set_index(["part", "reading"])
    assert pd.isna(ev5.loc[("detachment", C.WORDED), "holds"])           # nobody detaches
    assert "detachment not testable" in row(v, 5)["note"]
    # a significant rise of leaders is not the paper's "not significant"
    fm2 = sweep("Fmax", [1600.0, 2500.0], [2.0, 9.0], [2.4, 3.1])
    assert row(C.evaluate(inputs(substrates=subs, fmax=fm2), claims=[5]), 5)["verdict"] == C.PARTLY
    fc2 = sweep("Fcable", [100.0, 900.0], [8.0, 1.0], [2.0, 2.0])
    assert row(C.evaluate(inputs(substrates=subs, fcable=fc2), claims=[6]), 6)["verdict"] == C.NOT
    # an unpowered "no change": noisy runs against the substrates' small effect
    weak = substrates_table({"leader_pct_border": {"9.4kPa": 4.0, "21kPa": 4.5, "33kPa": 4.0}}, sd=0.05)
    fc3 = sweep("Fcable", [100.0, 900.0], [5.0, 5.0], [2.0, 2.0], sd=2.0)
    r = row(C.evaluate(inputs(substrates=weak, fcable=fc3), claims=[6]), 6)
    assert (r["verdict"], r["verdict_strict"]) == (C.REPRODUCED, C.NOT)
    # detachment at the high level, with fewer leaders in the runs that detach
    fm3 = sweep("Fmax", [1600.0, 2000.0, 2500.0], [5.0, 5.3, 4.0], [2.4, 2.7, 3.1],
                detached=lambda i, k: 3.0 if i == 2 and k < 3 else 0.0)
    fm3.loc[fm3["detached_pct"] > 0, "leader_pct_border"] -= 2.5
    ev = C.evaluate(inputs(substrates=subs, fmax=fm3), claims=[5]).evidence.set_index(["part", "reading"])
    assert ev.loc[("detachment", C.WORDED), "holds"] and ev.loc[("detachment", C.WORDED), "estimate"] < 0


@pytest.mark.parametrize("block", [None, "seed"])
def test_claims_and_stats_csv_agree_on_every_shared_p_value(block):
    """The claims read the rows of leadercells.stats: every p of evidence.csv taken from a test that
    stats.csv also holds is the same number, for independent runs and for common random numbers
    (blocked by seed)."""
    subs = substrates_table({"leader_pct_border": {"9.4kPa": 4.0, "21kPa": 9.0, "33kPa": 5.0},
                             "normalised_area": {"9.4kPa": 2.0, "21kPa": 2.1, "33kPa": 2.8},
                             "radial_velocity": {"9.4kPa": 1.0, "21kPa": 1.4, "33kPa": 1.7},
                             "piv_velocity": {"9.4kPa": 2.9, "21kPa": 3.7, "33kPa": 3.75},
                             "n_cells": {"9.4kPa": 490, "21kPa": 670, "33kPa": 595}}, sd=0.4)
    fm = sweep("Fmax", [1600.0, 2000.0, 2500.0], [2.0, 2.6, 3.1], [1.8, 2.0, 2.2], sd=1.3)
    fc = sweep("Fcable", [100.0, 500.0, 900.0], [8.0, 5.0, 2.5], [2.0, 2.0, 2.0], sd=2.0)
    blocks = {"substrates": block, "fmax": block, "fcable": block}
    v = C.evaluate(inputs(substrates=subs, fmax=fm, fcable=fc, blocks=blocks), claims=[1, 2, 3, 4, 5, 6])
    tested = ["leader_pct_border", "normalised_area", "radial_velocity", "piv_velocity", "n_cells"]
    csv = {claim: stats.stats_table(df, group, [c for c in tested if c in df], block=block)
           for claims, df, group in (((1, 2, 3, 4), subs, "substrate"), ((5,), fm, "Fmax"),
                                     ((6,), fc, "Fcable")) for claim in claims}
    ev = v.evidence[v.evidence["measurement"] != ""]
    assert len(ev) >= 15 and {1, 2, 3, 4, 5, 6} <= set(ev["claim"])
    for _, r in ev.iterrows():
        st = csv[r["claim"]]
        ga, gb = (st[c].map(lambda g: "" if pd.isna(g) else str(g)) for c in ("group_a", "group_b"))
        same = ((st["measurement"] == r["measurement"]) & (st["test"] == r["test"])
                & (ga == r["group_a"]) & (gb == r["group_b"]))
        m = st[same]
        assert len(m) == 1, (r["claim"], r["part"])
        want = m.iloc[0]["p"] if r["test"] == "anova" else m.iloc[0]["p_bonferroni"]
        assert r["p"] == want, (r["claim"], r["part"], r["p"], want)
        if np.isfinite(r["min_detectable"]):
            assert r["min_detectable"] == m.iloc[0]["min_detectable"]
        assert (m["design"] == (stats.BLOCKED if block else stats.INDEPENDENT)).all()


# --- the event claims: per-run tables ---------------------------------------------------------


def test_evaluate_on_a_subset_of_seeds_is_evaluate_on_the_filtered_tables():
    subs = substrates_table({"leader_pct_border": {"9.4kPa": 4.0, "21kPa": 9.0, "33kPa": 5.0},
                             "normalised_area": {"9.4kPa": 2.0, "21kPa": 2.1, "33kPa": 2.8}}, sd=1.0)
    pr = per_run_table({**onset_effects(), **division_effects()}, noise=0.05)
    reg = regions_table()
    full = inputs(substrates=subs, per_run=pr, regions=reg, n_boot=200)
    keep = [0, 2, 3]
    a = C.evaluate(full, seeds=keep, claims=[1, 2, 8, 9, 10])
    by_hand = inputs(substrates=subs[subs.seed.isin(keep)], per_run=pr[pr.seed.isin(keep)],
                     regions=reg[reg.seed.isin(keep)], n_boot=200)
    b = C.evaluate(by_hand, claims=[1, 2, 8, 9, 10])
    pd.testing.assert_frame_equal(a.table, b.table)
    pd.testing.assert_frame_equal(a.evidence, b.evidence)
    assert not a.evidence.equals(C.evaluate(full, claims=[1, 2, 8, 9, 10]).evidence)


def test_claim_11_tolerance():
    t1 = pd.DataFrame([dict(substrate="21kPa", n_seeds=6, distance_mean_um=17.5, distance_sd_um=4.2,
                            distance_mean_paper_um=17.69, distance_sd_paper_um=3.99, angle_sd_deg=19.3,
                            angle_sd_paper_deg=18.65)])
    assert row(C.evaluate(inputs(table1=t1), claims=[11]), 11)["verdict"] == C.REPRODUCED
    assert row(C.evaluate(inputs(table1=t1.assign(distance_sd_um=5.0)), claims=[11]), 11)["verdict"] == C.NOT


def test_claim_5_not_significant_counts_strictly_only_when_powered():
    subs = substrates_table({"leader_pct_border": {"9.4kPa": 4.0, "21kPa": 5.0, "33kPa": 4.0}}, sd=0.3)
    calm = sweep("Fmax", [1600.0, 2000.0, 2500.0], [5.0, 5.1, 5.2], [2.4, 2.7, 3.1], sd=0.2)
    noisy = sweep("Fmax", [1600.0, 2000.0, 2500.0], [5.0, 5.1, 5.2], [2.4, 2.7, 3.1], sd=3.0)
    for fm, powered in ((calm, True), (noisy, False)):
        ev = C.evaluate(inputs(substrates=subs, fmax=fm), claims=[5]).evidence.set_index(["part", "reading"])
        strict = ev.loc[("not_significant", C.STRICT)]
        assert ev.loc[("not_significant", C.WORDED), "holds"]
        assert strict["reference"] == pytest.approx(1.0, abs=0.5)           # the substrate effect
        assert bool(strict["holds"]) is powered, (strict["min_detectable"], strict["reference"])
        # the detectable difference is the ANOVA row's of stats.csv
        row = stats.anova_bonferroni(fm, "Fmax", "leader_pct_border").iloc[0]
        assert strict["min_detectable"] == row["min_detectable"] and strict["p"] == row["p"]
