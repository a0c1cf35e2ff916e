"""leadercells.reporting.fingers: the finger look's table from hand-built sheets and protrusions:
the means, sds, medians and counts per substrate, and the fingers check by the sanity limit."""

from __future__ import annotations

import pandas as pd
import pytest

from leadercells.reporting.fingers import fingers_markdown

SUBS = ("9.4kPa", "21kPa", "33kPa")


def tables(counts, lengths, fset="extension", t=16.0):
    """Two sheets per substrate with `counts[sub]` fingers each (and 3 spikes), every finger
    `lengths[sub]` um long, 40 um wide, 10 cells."""
    sheets, prot = [], []
    for sub in SUBS:
        for seed, c in zip((1000, 1001), counts[sub]):
            sheets.append({"fset": fset, "substrate": sub, "seed": seed, "time": t,
                           "finger_count": c, "spike_count": 3, "n_fingers": c + 3,
                           "finger_length": lengths[sub] if c else float("nan"),
                           "velocity_corr_length": 80.0, "hole_pct": 1.0 * seed % 2})
            prot += [{"fset": fset, "substrate": sub, "seed": seed, "time": t, "kind": "finger",
                      "L": lengths[sub], "W": 40.0, "N": 10} for _ in range(c)]
            prot += [{"fset": fset, "substrate": sub, "seed": seed, "time": t, "kind": "spike",
                      "L": 30.0, "W": 10.0, "N": 2} for _ in range(3)]
    return pd.DataFrame(sheets), pd.DataFrame(prot)


def row(md):
    return [c.strip() for c in md.splitlines()[-1].strip("|").split("|")]


def test_the_row_reads_the_tables():
    sheets, prot = tables({"9.4kPa": (1, 3), "21kPa": (2, 2), "33kPa": (0, 2)},
                          {"9.4kPa": 60.0, "21kPa": 45.0, "33kPa": 90.0})
    md = fingers_markdown(sheets, prot)
    assert md.startswith("Sheets per set, substrate and frame: 2.")
    cells = row(md)
    assert cells[:2] == ["calibrated + extension", "16"]
    assert cells[2] == "2.00 ± 1.41 / 2.00 ± 0.00 / 1.00 ± 1.41"
    assert cells[3] == "3.00 ± 0.00 / 3.00 ± 0.00 / 3.00 ± 0.00"
    assert cells[4] == "5.00 / 5.00 / 4.00"
    assert cells[5:8] == ["60 / 45 / 90", "40 / 40 / 40", "10 / 10 / 10"]
    assert cells[8] == "4/4 / 0/4 / 2/2"              # L >= 50 um
    assert cells[9] == "80 / 80 / 80"
    assert cells[10] == "0.5 / 0.5 / 0.5"             # holes: 0 and 1 % of the area
    assert cells[11] == "fails"                        # mean L 45 um on 21 kPa
    assert row(fingers_markdown(sheets.drop(columns="hole_pct"), prot))[10] == "- / - / -"


@pytest.mark.parametrize("counts, lengths, check", [
    ({"9.4kPa": (1, 1), "21kPa": (1, 1), "33kPa": (2, 0)}, 60.0, "passes"),
    ({"9.4kPa": (1, 1), "21kPa": (1, 0), "33kPa": (2, 0)}, 60.0, "fails"),   # 0.5 per 21 kPa sheet
    ({"9.4kPa": (0, 0), "21kPa": (1, 1), "33kPa": (1, 1)}, 60.0, "fails"),   # none on 9.4 kPa
])
def test_the_fingers_check_is_the_sanity_limits(counts, lengths, check):
    sheets, prot = tables(counts, dict.fromkeys(SUBS, lengths))
    cells = row(fingers_markdown(sheets, prot))
    assert cells[11] == check
    if counts["9.4kPa"] == (0, 0):
        assert cells[5].startswith("-")            # no finger: no median
    assert row(fingers_markdown(sheets, prot, {"min_fingers": 0.4}))[11] == \
        ("passes" if counts["9.4kPa"] != (0, 0) else "fails")
