"""The one evaluator by kind (claims.kinds): each kind's margin and evidence on tiny tables whose
answers are worked out by hand; the kinds without a margin refuse one; a group that cannot be
tested makes its claim (or only its parts) not testable as the definition says."""
import math

import numpy as np
import pandas as pd
import pytest
from scipy.stats import t as student

from leadercells.claims import definitions as D
from leadercells.claims import verdicts as C
from leadercells.claims.inputs import ClaimInputs
from leadercells.claims.kinds import KIND, margin

SUBS = ("9.4kPa", "21kPa", "33kPa")


def substrates(shift):
    """Three runs a substrate, 1, 2, 3 plus shift[substrate]: the pooled sd is 1 (ss 2 per
    substrate over 2 degrees of freedom), so d(a, b) is the difference of the shifts."""
    return pd.DataFrame([{"substrate": s, "seed": k, "v": float(v + shift[s])}
                         for s in SUBS for k, v in enumerate((1, 2, 3))])


def sweep(means, x="Fmax", detached=None):
    rows = [{"substrate": "33kPa", "seed": k, x: lv, "v": float(m + d), "w": float(m + d),
             "detached_pct": 0.0}
            for lv, m in means.items() for k, d in enumerate((-1, 0, 1))]
    df = pd.DataFrame(rows)
    if detached is not None:
        df["detached_pct"] = detached
    return df


def part(kind, name="p", **kw):
    exp = "fmax" if KIND[kind].sweep else "substrates"
    return D.ClaimPart(name, 1, name, exp, kw.pop("observable", "v"), kind, **kw)


def test_every_kind_has_one_entry_and_the_margin_kinds_are_parts():
    assert set(KIND) == set(D.KINDS) | set(D.VERDICT_KINDS)
    assert all(KIND[k].margin is not None for k in D.KINDS)
    assert all(KIND[k].margin is None for k in D.VERDICT_KINDS)
    assert all(p.kind in D.KINDS for p in D.PARTS.values())
    with pytest.raises(ValueError, match="margin kind 'detachment'"):
        margin(part("detachment", x="Fmax"), {"fmax": sweep({1.0: 0.0, 2.0: 1.0})})


def test_the_margins_by_hand():
    tables = {"substrates": substrates({"9.4kPa": 0.0, "21kPa": 4.0, "33kPa": 1.0})}
    # highest: min(d(21, 9.4), d(21, 33)) = min(4, 3); its 95 % bound d - t(0.95, 4) sqrt(2/3)
    assert margin(part("highest", top="21kPa"), tables) == pytest.approx(3.0)
    assert margin(part("highest", top="21kPa"), tables, alpha=0.05) == pytest.approx(
        3.0 - student.ppf(0.95, 4) * math.sqrt(2 / 3))
    # order 21 > 33 > 9.4: min(3, 1); the wrong order: min(-3, ...) < 0
    assert margin(part("order", order=("21kPa", "33kPa", "9.4kPa")), tables) == pytest.approx(1.0)
    assert margin(part("order", order=("9.4kPa", "33kPa", "21kPa")), tables) == pytest.approx(-3.0)
    # similar: tolerance - |d|
    assert margin(part("similar", pair=("9.4kPa", "33kPa")), tables) == pytest.approx(0.0)
    assert margin(part("similar", pair=("9.4kPa", "33kPa")), tables, 2.5) == pytest.approx(1.5)
    # a sweep: level means 0 and 2 (x 1 and 2), within sd 1: flat 1 - 2, slope 2 over the range
    fmax = {"fmax": sweep({1.0: 0.0, 2.0: 2.0})}
    assert margin(part("flat", x="Fmax"), fmax) == pytest.approx(-1.0)
    assert margin(part("slope", x="Fmax"), fmax) == pytest.approx(2.0)
    # the same by name, for a defined part, reads the definition's table
    t = {"substrates": substrates({"9.4kPa": 0.0, "21kPa": 4.0, "33kPa": 1.0}).rename(
        columns={"v": "leader_pct_border"})}
    assert margin("claim1_top", t) == pytest.approx(3.0)
    assert margin("claim1_similar", t) == pytest.approx(0.0)


def claim(*groups, central=(), **words):
    return D.Claim(1, "a claim", parts=groups, central=central, **words)


def evaluate(cl, **tables):
    from leadercells.claims.evaluator import evaluate_claim

    row, rows = evaluate_claim(cl, ClaimInputs(**tables))
    return row, pd.DataFrame(rows)


def test_the_evidence_by_kind_by_hand():
    subs = substrates({"9.4kPa": 0.0, "21kPa": 4.0, "33kPa": 0.0})
    cl = claim((part("highest", top="21kPa"),
                D.ClaimPart("q", 1, "q", "substrates", "v", "similar", pair=("9.4kPa", "33kPa"))),
               ours=("{p.describe}",), detail="{p.is_top} {q.reference:.3g}")
    row, ev = evaluate(cl, substrates=subs)
    w = ev[ev["reading"] == C.WORDED].set_index("part")
    assert bool(w.loc["p", "holds"]) and w.loc["p", "estimate"] == pytest.approx(4.0)
    assert bool(w.loc["q", "holds"]) and w.loc["q", "p"] == pytest.approx(1.0)   # equal groups
    s = ev[ev["reading"] == C.STRICT].set_index("part")
    assert s.loc["q", "reference"] == pytest.approx(4.0)      # the top part's smaller difference
    assert list(ev["reading"]) == [C.WORDED, C.WORDED, C.STRICT, C.REPORTED, C.REPORTED, C.STRICT]
    assert row["verdict"] == C.REPRODUCED and row["detail"] == "True 4"
    assert row["ours"] == "9.4kPa: 2 +- 1 (n=3); 21kPa: 6 +- 1 (n=3); 33kPa: 2 +- 1 (n=3)"


def test_the_sweep_kinds_and_detachment_by_hand():
    # leader v rises 0 -> 2 over the runs without detachment; the one detached run at x = 2 has
    # the fewest (v - 5): attached_slope holds, detachment's as-worded part holds
    df = sweep({1.0: 0.0, 2.0: 2.0}, detached=[0, 0, 0, 0, 0, 5.0])
    df.loc[5, "v"] = -3.0
    cl = claim((part("attached_slope", x="Fmax"), part("flat", "f", x="Fmax", observable="w")),
               (D.ClaimPart("d", 1, "d", "fmax", "v", "detachment", x="Fmax",
                            untestable="no detachment: {why}", note_untestable=True),))
    subs = substrates({"9.4kPa": 0.0, "21kPa": 1.0, "33kPa": 0.0}).rename(columns={"v": "w"})
    _, ev = evaluate(cl, fmax=df, substrates=subs)
    w = ev[ev["reading"] == C.WORDED].set_index("part")
    assert bool(w.loc["p", "holds"]) and w.loc["p", "n"] == 5
    assert w.loc["p", "estimate"] == pytest.approx(np.polyfit([1, 1, 1, 2, 2], [-1, 0, 1, 1, 2], 1)[0])
    assert bool(w.loc["d", "holds"]) and w.loc["d", "n"] == 1
    s = ev[ev["reading"] == C.STRICT].set_index("part")
    assert s.loc["f", "reference"] == pytest.approx(1.0)       # the substrate effect on w
    assert "p" not in s.index                                  # attached_slope: as worded only
    # no run detaches: only the detachment part is not testable, and the note says so
    row, ev = evaluate(cl, fmax=df.assign(detached_pct=0.0), substrates=subs)
    d = ev[ev["part"] == "d"]
    assert d["holds"].isna().all() and (d["what"] == "no detachment: detached_pct is 0 in every "
                                                      "run (constant)").all()
    assert row["note"].startswith("no detachment") and row["verdict"] != C.NOT_TESTABLE
    # the first group's quantity constant: a claim of one group, or a central part, is not testable
    flat = df.assign(v=1.0)
    row, ev = evaluate(D.Claim(1, "x", parts=cl.parts[:1]), fmax=flat, substrates=subs)
    assert row["verdict"] == C.NOT_TESTABLE and list(ev["part"]) == ["all", "all"]
    row, ev = evaluate(D.Claim(1, "x", parts=cl.parts, central=("p",)), fmax=flat, substrates=subs)
    assert row["verdict"] == C.NOT_TESTABLE and list(ev["part"]) == ["all", "all"]
    row, ev = evaluate(D.Claim(1, "x", parts=cl.parts), fmax=flat, substrates=subs)
    gone = ev[ev["holds"].isna()]
    assert list(gone["part"]) == ["p", "p", "f", "f"] and (gone["what"] == "v is 1 in every run "
                                                           "(constant)").all()
    assert ev[ev["part"] == "d"]["holds"].notna().all()
