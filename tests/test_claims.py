"""The claims' tests on hand-built tables with known verdicts."""
import numpy as np
import pandas as pd
import pytest

from leadercells.measure import claims as C

SUBS = C.SUBSTRATES


def substrates_table(means: dict, sd: float = 0.5, n: int = 6, seed: int = 0) -> pd.DataFrame:
    """Runs with the given per-substrate means of each measurement (normal, fixed sd)."""
    rng = np.random.default_rng(seed)
    rows = []
    for s in SUBS:
        for k in range(n):
            row = {"substrate": s, "seed": k}
            for col, m in means.items():
                noise = rng.standard_normal()
                row[col] = m[s] + sd * noise
            rows.append(row)
    return pd.DataFrame(rows)


def test_claim_1_reproduced_partly_not():
    good = substrates_table({"leader_pct_border": {"9.4kPa": 4.0, "21kPa": 9.0, "33kPa": 4.0}}, sd=0.3)
    assert C.claim_1(good)["verdict"] == C.REPRODUCED
    # 21 kPa highest but 9.4 and 33 kPa clearly different: not all parts hold
    split = substrates_table({"leader_pct_border": {"9.4kPa": 2.0, "21kPa": 9.0, "33kPa": 5.0}}, sd=0.3)
    assert C.claim_1(split)["verdict"] == C.PARTLY
    wrong = substrates_table({"leader_pct_border": {"9.4kPa": 9.0, "21kPa": 6.0, "33kPa": 3.0}}, sd=0.3)
    assert C.claim_1(wrong)["verdict"] == C.NOT


def test_not_significant_needs_power():
    """A similar pair that is only 'similar' because the runs are too noisy is not reproduced."""
    noisy = substrates_table({"leader_pct_border": {"9.4kPa": 4.0, "21kPa": 30.0, "33kPa": 4.0}},
                             sd=12.0, n=3)
    r = C.claim_1(noisy)
    assert "detectable difference" in r["detail"]
    assert r["verdict"] != C.REPRODUCED


def test_detectable_difference_matches_power_formula():
    # equal groups of n, sd 1: d from statsmodels; the difference scales with the sd
    a, b = np.array([0.0, 1.0, 2.0, 3.0]), np.array([1.0, 2.0, 3.0, 4.0])
    d1 = C.detectable_difference(a, b, 0.05)
    d2 = C.detectable_difference(3 * a, 3 * b, 0.05)
    assert d2 == pytest.approx(3 * d1)
    # more runs -> smaller detectable difference
    assert C.detectable_difference(np.tile(a, 4), np.tile(b, 4), 0.05) < d1


def test_claims_3_and_4():
    t = substrates_table({"radial_velocity": {"9.4kPa": 1.0, "21kPa": 2.0, "33kPa": 4.0},
                          "piv_velocity": {"9.4kPa": 2.0, "21kPa": 3.0, "33kPa": 5.0},
                          "n_cells": {"9.4kPa": 500, "21kPa": 700, "33kPa": 600}}, sd=0.2)
    assert C.claim_3(t)["verdict"] == C.REPRODUCED
    assert C.claim_4(t)["verdict"] == C.REPRODUCED
    t2 = t.assign(piv_velocity=t["piv_velocity"].where(t.substrate != "9.4kPa", 9.0))
    assert C.claim_3(t2)["verdict"] == C.PARTLY
    t3 = t.assign(n_cells=t["n_cells"].where(t.substrate != "33kPa", 900))
    assert C.claim_4(t3)["verdict"] == C.NOT


def sweep(key, levels, lead, area, sd=0.3, n=6, seed=1):
    rng = np.random.default_rng(seed)
    rows = []
    for lv, l, a in zip(levels, lead, area):
        for k in range(n):
            rows.append({key: lv, "seed": k, "leader_pct_border": l + sd * rng.standard_normal(),
                         "normalised_area": a + 0.02 * rng.standard_normal(), "detached_pct": 0.0})
    return pd.DataFrame(rows)


def test_claims_5_and_6():
    fm = sweep("Fmax", [1600.0, 2500.0], [5.0, 5.1], [2.4, 3.1])
    assert C.claim_5(fm, reference_effect=3.0)["verdict"] == C.REPRODUCED
    # a significant rise of leaders is not the paper's "not significant"
    fm2 = sweep("Fmax", [1600.0, 2500.0], [2.0, 9.0], [2.4, 3.1])
    assert C.claim_5(fm2, reference_effect=3.0)["verdict"] == C.PARTLY
    fc = sweep("Fcable", [100.0, 900.0], [5.0, 5.0], [2.0, 2.0])
    assert C.claim_6(fc, reference_effect=3.0)["verdict"] == C.REPRODUCED
    fc2 = sweep("Fcable", [100.0, 900.0], [8.0, 1.0], [2.0, 2.0])
    assert C.claim_6(fc2, reference_effect=3.0)["verdict"] == C.NOT
    # unpowered "no change": reference effect smaller than what the test could see
    assert C.claim_6(fc, reference_effect=0.01)["verdict"] == C.PARTLY


def events_table(order_diff=(0.1, 0.02), density_diff=(0.05, 0.01), div_before=(-0.02, 0.005),
                 div_after=(0.2, 0.02)):
    rows = []
    for s, m in zip(SUBS, (0.2, 0.3, 0.4)):
        for lag in (-120, -60, -30, -15, 0):
            d, h = order_diff
            rows.append(dict(substrate=s, event="onset", lag_min=lag, quantity="order_100um",
                             event_mean=m, control_mean=m - d, difference=d, ci_low=d - h,
                             ci_high=d + h, n_events=20, n_runs=6))
            for q, v in (("order_edge", m + 0.1), ("order_interior", m - 0.1)):
                rows.append(dict(substrate=s, event="onset", lag_min=lag, quantity=q, event_mean=v,
                                 control_mean=v, difference=0, ci_low=-1, ci_high=1, n_events=20, n_runs=6))
            d, h = density_diff
            rows.append(dict(substrate=s, event="onset", lag_min=lag, quantity="density_behind",
                             event_mean=1 + d, control_mean=1, difference=d, ci_low=d - h,
                             ci_high=d + h, n_events=20, n_runs=6))
        for lag, (d, h) in zip((-60, -30, -15, 5), (div_before,) * 3 + (div_after,)):
            rows.append(dict(substrate=s, event="division", lag_min=lag, quantity="divergence_site",
                             event_mean=d, control_mean=0, difference=d, ci_low=d - h, ci_high=d + h,
                             n_events=50, n_runs=6))
    return pd.DataFrame(rows)


def test_claims_8_9_10():
    e = events_table()
    assert C.claim_8(e)["verdict"] == C.REPRODUCED
    assert C.claim_9(e)["verdict"] == C.REPRODUCED
    assert C.claim_10(e)["verdict"] == C.REPRODUCED
    flat = events_table(order_diff=(0.0, 0.05), density_diff=(0.0, 0.05), div_before=(0.0, 0.01),
                        div_after=(0.0, 0.01))
    assert C.claim_10(flat)["verdict"] == C.NOT
    assert C.claim_9(flat)["verdict"] == C.NOT
    assert C.claim_8(flat)["verdict"] == C.PARTLY  # ranking and edge > interior still hold


def test_claim_7():
    rows = []
    for s, tort in zip(SUBS, (1.2, 2.0, 1.2)):
        for run in range(6):
            for k in range(4):
                rows.append(dict(substrate=s, run=f"{s}_{run}", tortuosity=tort + 0.01 * k + 0.02 * run,
                                 origin="border" if k < 3 else "interior"))
    on = pd.DataFrame(rows)
    assert C.claim_7(on)["verdict"] == C.REPRODUCED
    on2 = on.assign(origin="interior")
    assert C.claim_7(on2)["verdict"] == C.PARTLY


def test_claim_11_tolerance():
    t1 = pd.DataFrame([dict(substrate="21kPa", n_seeds=6, distance_mean_um=17.5, distance_sd_um=4.2,
                            distance_mean_paper_um=17.69, distance_sd_paper_um=3.99, angle_sd_deg=19.3,
                            angle_sd_paper_deg=18.65)])
    assert C.claim_11(t1)["verdict"] == C.REPRODUCED
    assert C.claim_11(t1.assign(distance_sd_um=5.0))["verdict"] == C.NOT


def test_sanity_and_scores():
    base = substrates_table({"leader_pct_border": {"9.4kPa": 4.0, "21kPa": 9.0, "33kPa": 4.0},
                             "normalised_area": {"9.4kPa": 2.0, "21kPa": 2.0, "33kPa": 2.8},
                             "radial_velocity": {"9.4kPa": 1.0, "21kPa": 2.0, "33kPa": 4.0},
                             "piv_velocity": {"9.4kPa": 2.0, "21kPa": 3.0, "33kPa": 5.0},
                             "n_cells": {"9.4kPa": 500, "21kPa": 700, "33kPa": 600},
                             "n_fingers": {s: 3.0 for s in SUBS}, "off_sheet_pct": {s: 0.5 for s in SUBS},
                             "psi6": {s: 0.05 for s in SUBS}, "facet": {s: 0.02 for s in SUBS}}, sd=0.05)
    s = C.sanity(base)
    assert s["sane"]
    lattice = base.assign(psi6=0.4)
    assert not C.sanity(lattice)["sane_lattice"] and not C.sanity(lattice)["sane"]
    fm = sweep("Fmax", [1600.0, 2500.0], [5.0, 5.1], [2.4, 3.1])
    fc = sweep("Fcable", [100.0, 900.0], [5.0, 5.0], [2.0, 2.0])
    scores = C.variant_scores({"good": {"substrates": base, "fmax": fm, "fcable": fc},
                               "lattice": {"substrates": lattice, "fmax": fm, "fcable": fc}},
                              {"good": {}, "lattice": {"sector_frame": "lab"}})
    assert list(scores["variant"]) == ["good", "lattice"]
    assert scores.loc[0, "score"] == scores.loc[1, "score"] == 6.0
    assert scores.loc[1, "knobs"] == "sector_frame=lab"


def test_markdown_tables_carry_the_verdicts():
    t = substrates_table({"leader_pct_border": {"9.4kPa": 4.0, "21kPa": 9.0, "33kPa": 4.0}}, sd=0.3)
    md = C.claims_markdown(pd.DataFrame([C.claim_1(t)]))
    assert md.splitlines()[2].startswith("| 1 | reproduced |")
