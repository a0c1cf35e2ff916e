"""The documents' tables (leadercells.reporting.tables): summary, matched controls, robustness,
claims and held-out tables from hand-built results."""

import numpy as np
import pandas as pd

from leadercells import reporting as R


def test_summary_table_is_mean_and_sd_over_runs():
    subs = pd.DataFrame({"substrate": ["9.4kPa"] * 3 + ["33kPa"] * 2,
                         "leader_pct_border": [1.0, 2.0, 3.0, 10.0, 12.0],
                         "n_cells": [100, 110, 120, 300, 310]})
    md = R.summary_markdown(subs).splitlines()
    assert md[0] == "| substrate | runs | leaders (% of border) | cells |"
    assert md[2] == "| 9.4 kPa | 3 | 2.0 +- 1.0 | 110 +- 10 |"
    assert md[3] == "| 33 kPa | 2 | 11.0 +- 1.4 | 305 +- 7 |"


def test_matched_controls_table_reads_events_csv():
    rows = []
    for ctrl, c_mean in (("matched", 0.30), ("control", 0.25)):
        rows.append(dict(substrate="21kPa", event="onset", lag_min=-120.0, quantity="order_100um",
                         controls=ctrl, event_mean=0.34, control_mean=c_mean,
                         difference=0.34 - c_mean, ci_low=0.01, ci_high=0.08, n_events=104,
                         n_controls=312, n_runs=6, event_negative_pct=9.6, control_negative_pct=10.0))
    md = R.matched_markdown(pd.DataFrame(rows)).splitlines()
    assert len(md) == 3
    cells = [c.strip() for c in md[2].split("|")[1:-1]]
    assert cells[:5] == ["8: order within 100 um", "21kPa", "-120", "0.34", "0.3"]
    assert cells[5].startswith("+0.04 [") and cells[6] == "0.25" and cells[8] == "104"
    assert np.isclose(float(cells[7].split()[0]), 0.09)


def _robustness_rows():
    from leadercells.studies.robustness.analysis import ROBUSTNESS_COLUMNS

    rows = []
    for claim, (v, share, vs, ss, settled, need) in {
            1: ("partly", 0.55, "not reproduced", 0.9, "no", 61.0),
            4: ("reproduced", 1.0, "reproduced", 0.97, "yes", np.nan),
            10: ("not reproduced", 0.4, "not reproduced", 0.6, "no", np.inf)}.items():
        r = dict.fromkeys(ROBUSTNESS_COLUMNS, np.nan)
        r.update(claim=claim, paper=f"claim {claim}", seeds="1000-1023", n_seeds=24, verdict=v,
                 share=share, verdict_strict=vs, share_strict=ss, disjoint="2/4", disjoint_strict="4/4",
                 settled=settled, seeds_needed=need, set_size=6, sets_resampled=200, sets_disjoint=4,
                 commit="abc1234", verdict_unmatched="partly" if claim == 10 else np.nan,
                 share_unmatched=0.25 if claim == 10 else np.nan, shares_worded=f"{v} {share:.2f}",
                 effects="top: 1 [0.5, 1.5]", unsettled="top: 61" if claim == 1 else "")
        rows.append(r)
    return pd.DataFrame(rows)


def test_robustness_tables_read_robustness_csv():
    md = R.robustness_markdown(_robustness_rows()).splitlines()
    assert md[0].startswith("| claim | as worded on 24 seeds | sets of 6 giving it | strict on 24 seeds")
    cells = [c.strip() for c in md[2].split("|")[1:-1]]
    assert cells == ["1", "partly", "55 %", "not reproduced", "90 %", "2/4, 4/4", "", "no", "61"]
    assert md[3].endswith("| yes |  |") and "partly (25 %)" in md[4]
    assert "never (an effect of 0)" in md[4]
    assert "Seeds 1000-1023 (commit abc1234); shares over 200 sets of 6 seeds" in md[-1]
    detail = R.robustness_detail_markdown(_robustness_rows()).splitlines()
    assert [c.strip() for c in detail[2].split("|")[1:-1]][3:5] == ["top: 1 [0.5, 1.5]", "top: 61"]


def test_claims_table_shows_how_often_six_seeds_give_each_verdict_when_a_robustness_run_exists():
    base = pd.DataFrame({"claim": [1, 2], "paper": ["a", "b"], "verdict": ["partly", "reproduced"],
                         "p": [0.05, 0.9], "verdict_strict": ["not reproduced", "reproduced"],
                         "p_strict": [1.0, 0.9], "verdict_unmatched": [np.nan, np.nan],
                         "note": [np.nan, "x"]})
    plain = R.claims_markdown(base)
    assert "six seeds" not in plain and len(plain.splitlines()) == 4
    six = base.assign(six_seeds=[0.55, 1.0], six_seeds_strict=[0.9, 0.97],
                      robustness_run="commit abc1234, seeds 1000-1023, 200 resampled sets of 6")
    md = R.claims_markdown(six).splitlines()
    assert "six seeds give it (worded / strict)" in md[0]
    assert md[2].endswith("| 55 % / 90 % |  |") and md[3].endswith("| 100 % / 97 % | x |")
    assert md[-1].startswith("Six seeds give it: the share of the six-seed sets of the last "
                             "robustness run (commit abc1234, seeds 1000-1023")


def test_short_claims_table_is_one_row_per_claim_with_both_verdicts():
    table = pd.DataFrame({"claim": [1, 2, 11], "paper": ["a", "b; c", "d"],
                          "verdict": ["partly", "reproduced", "not testable"], "p": [0.05, 0.9, np.nan],
                          "verdict_strict": ["not reproduced", "reproduced", "not testable"],
                          "six_seeds": [0.5, 1.0, 1.0], "note": ["x", np.nan, np.nan]})
    md = R.claims_short_markdown(table).splitlines()
    assert md[0] == "| claim | as worded | strict |" and len(md) == 2 + 3
    assert md[2:] == ["| 1. a | partly | not reproduced |", "| 2. b; c | reproduced | reproduced |",
                      "| 11. d | not testable | not testable |"]


def test_heldout_short_table_pairs_each_claims_verdicts_for_both_sets():
    rob = pd.DataFrame({"claim": [1, 2, 3], "seeds": "1000-1023", "n_seeds": 24,
                        "verdict": ["not reproduced", "partly", "reproduced"],
                        "verdict_strict": ["not reproduced", "partly", "partly"]})
    cal = pd.DataFrame({"claim": [2, 1], "verdict": ["reproduced", "partly"],
                        "verdict_strict": ["partly", "not reproduced"]})
    md = R.claims_heldout_short_markdown(rob, cal).splitlines()
    assert md[0] == "| claim | Table 2: as worded | strict | calibrated: as worded | strict |"
    assert md[2:5] == ["| 1 | not reproduced | not reproduced | partly | not reproduced |",
                       "| 2 | partly | partly | reproduced | partly |",
                       "| 3 | reproduced | partly | - | - |"]
    assert md[-1] == "Seeds 1000-1023 (24 per condition), held out from every search."


def test_heldout_block_pairs_verdicts_and_reads_similar_parts_as_equivalence():
    rob = pd.DataFrame({"claim": [1, 2], "verdict": ["not reproduced", "partly"], "share": [0.8, 0.5],
                        "verdict_strict": ["not reproduced", "partly"], "share_strict": [1.0, 0.5],
                        "n_seeds": 24, "seeds": "1000-1023", "commit": "abc"})
    cal = rob.assign(verdict=["partly", "partly"], share=[0.9, 0.4], commit="def").iloc[::-1]
    rng = np.random.default_rng(0)
    noise = rng.normal(0, 1, 24)

    def subs(shift):
        return pd.DataFrame([{"substrate": s, "seed": i, "leader_pct_border": v + (shift if s == "21kPa" else 0)}
                             for s in ("9.4kPa", "21kPa", "33kPa") for i, v in enumerate(noise)])
    margins = ["claim1_top", "claim1_similar"]
    md = R.heldout_markdown(rob, cal, {"substrates": subs(0.0)}, {"substrates": subs(3.0)}, margins)
    lines = md.splitlines()
    assert lines[2] == "| 1 | no (80 %) | no (100 %) | partly (90 %) | no (100 %) |"    # matched by claim
    # identical 9.4 and 33 kPa runs: d = 0, the equivalence bound 1 - t(0.95, 46) sqrt(2/24) > 0
    sim = next(line for line in lines if line.startswith("| claim1_similar"))
    assert "+0.52 held" in sim and sim.count("held") == 2
    top = next(line for line in lines if line.startswith("| claim1_top"))
    assert "not held" in top.split("|")[4] and " held" in top.split("|")[6]
