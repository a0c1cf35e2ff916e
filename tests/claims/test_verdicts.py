"""The claims on hand-built tables with known verdicts, both readings, the statistics they share with
stats.csv, 'not testable', and evaluation on subsets of seeds."""
import numpy as np
import pandas as pd
import pytest

from leadercells import stats
from leadercells.claims import verdicts as C
from leadercells.claims.variant_scores import sanity, variant_scores

SUBS = C.SUBSTRATES


def substrates_table(means: dict, sd: float = 0.5, n: int = 6, seed: int = 0) -> pd.DataFrame:
    """Runs with the given per-substrate means of each measurement (normal, fixed sd)."""
    rng = np.random.default_rng(seed)
    rows = []
    for s in SUBS:
        for k in range(n):
            row = {"substrate": s, "seed": k, "run": f"{s}_seed{k}"}
            for col, m in means.items():
                row[col] = m[s] + sd * rng.standard_normal()
            rows.append(row)
    return pd.DataFrame(rows)


def sweep(key, levels, lead, area, sd=0.3, n=6, seed=1, detached=None):
    rng = np.random.default_rng(seed)
    rows = []
    for i, (lv, ld, a) in enumerate(zip(levels, lead, area)):
        for k in range(n):
            rows.append({key: lv, "seed": k, "leader_pct_border": ld + sd * rng.standard_normal(),
                         "normalised_area": a + 0.02 * rng.standard_normal(),
                         "detached_pct": 0.0 if detached is None else detached(i, k)})
    return pd.DataFrame(rows)


def inputs(**tables) -> C.ClaimInputs:
    return C.ClaimInputs(**tables)


def row(verdicts, claim):
    return verdicts.table.set_index("claim").loc[claim]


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


# --- the event claims: per-run tables ---------------------------------------------------------

def per_run_table(effects: dict, n_runs=6, seed=0, noise=0.01):
    """A per_run.csv with, per substrate and run, the event, random-control and matched-control
    sums of each (event, quantity, lag) given as {(event, quantity, lag): (event, control, matched)}
    means; 10 samples per group and run, run-level noise."""
    rng = np.random.default_rng(seed)
    rows = []
    for s in SUBS:
        for k in range(n_runs):
            for (ev, q, lag), means in effects.items():
                for g, m in zip(("event", "control", "matched"), means):
                    v = m + noise * rng.standard_normal()
                    rows.append(dict(run=f"{s}_seed{k}", substrate=s, seed=k, event=ev, group=g,
                                     lag_min=float(lag), quantity=q, n=10, sum=10 * v,
                                     sum_sq=10 * v * v, n_negative=5 if v < 0 else 0))
    return pd.DataFrame(rows)


def regions_table(sheet=(0.2, 0.3, 0.4), edge=(0.4, 0.5, 0.6), deep=(0.0, 0.1, 0.2), n_runs=6):
    rng = np.random.default_rng(4)
    return pd.DataFrame([dict(run=f"{s}_seed{k}", substrate=s, seed=k,
                              order_sheet=sheet[i] + 0.01 * rng.standard_normal(),
                              order_edge=edge[i] + 0.01 * rng.standard_normal(),
                              order_deep=deep[i] + 0.01 * rng.standard_normal(), n_frames=41)
                         for i, s in enumerate(SUBS) for k in range(n_runs)])


ONSET_LAGS = (-120, -60, -30, -15, 0)


def onset_effects(order=(0.5, 0.4, 0.45), change=(0.05, 0.0, -0.01), level=(1.0, 1.0, 1.0)):
    e = {}
    for lag in ONSET_LAGS:
        e[("onset", "order_100um", lag)] = order
        e[("onset", "follower_density_behind", lag)] = level
    e[("onset", "follower_density_change", 0)] = change
    return e


def division_effects(before=(-0.02, 0.0, 0.0), after=(0.1, 0.0, 0.0)):
    e = {}
    for lag in (-60, -30, -15, 5):
        m = before if lag < 0 else after
        for q in ("divergence_site", "divergence_cells"):
            e[("division", q, lag)] = m
    e[("division", "dip_site", -15)] = (0.2, 0.15, 0.1)     # events, random, matched controls
    e[("division", "dip_cells", -15)] = (0.2, 0.15, 0.1)
    return e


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


def test_claim_11_tolerance():
    t1 = pd.DataFrame([dict(substrate="21kPa", n_seeds=6, distance_mean_um=17.5, distance_sd_um=4.2,
                            distance_mean_paper_um=17.69, distance_sd_paper_um=3.99, angle_sd_deg=19.3,
                            angle_sd_paper_deg=18.65)])
    assert row(C.evaluate(inputs(table1=t1), claims=[11]), 11)["verdict"] == C.REPRODUCED
    assert row(C.evaluate(inputs(table1=t1.assign(distance_sd_um=5.0)), claims=[11]), 11)["verdict"] == C.NOT


def test_sanity_and_scores():
    base = substrates_table({"leader_pct_border": {"9.4kPa": 4.0, "21kPa": 9.0, "33kPa": 4.0},
                             "normalised_area": {"9.4kPa": 2.0, "21kPa": 2.0, "33kPa": 2.8},
                             "radial_velocity": {"9.4kPa": 1.0, "21kPa": 2.0, "33kPa": 4.0},
                             "piv_velocity": {"9.4kPa": 2.0, "21kPa": 3.0, "33kPa": 5.0},
                             "n_cells": {"9.4kPa": 500, "21kPa": 700, "33kPa": 600},
                             "n_fingers": {s: 3.0 for s in SUBS}, "off_sheet_pct": {s: 0.5 for s in SUBS},
                             "psi6": {s: 0.05 for s in SUBS}, "facet": {s: 0.02 for s in SUBS}}, sd=0.05)
    assert sanity(base)["sane"]
    # the config's lattice limit is 0.10: 0.12 fails it
    lattice = base.assign(psi6=0.12)
    assert not sanity(lattice)["sane_lattice"] and not sanity(lattice)["sane"]
    fm = sweep("Fmax", [1600.0, 2500.0], [5.0, 5.1], [2.4, 3.1])
    fc = sweep("Fcable", [100.0, 900.0], [5.0, 5.0], [2.0, 2.0])
    scores = variant_scores({"good": {"substrates": base, "fmax": fm, "fcable": fc},
                             "lattice": {"substrates": lattice, "fmax": fm, "fcable": fc}},
                            {"good": {}, "lattice": {"sector_frame": "lab"}})
    assert list(scores["variant"]) == ["good", "lattice"]
    table = C.evaluate(inputs(substrates=base, fmax=fm, fcable=fc), claims=[1, 2, 3, 4, 5, 6]).table
    want = sum({C.REPRODUCED: 1.0, C.PARTLY: 0.5}.get(v, 0.0) for v in table["verdict"])
    assert scores.loc[0, "score"] == scores.loc[1, "score"] == want >= 5.0
    assert scores.loc[1, "knobs"] == "sector_frame=lab"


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
