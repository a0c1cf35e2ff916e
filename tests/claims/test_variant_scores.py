"""The variants' sanity checks and scores (leadercells.claims.variant_scores)."""
from testkit.claims import SUBS, inputs, substrates_table, sweep

from leadercells.claims import verdicts as C
from leadercells.claims.variant_scores import sanity, variant_scores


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
