"""leadercells.studies.robustness.settling: which verdicts more seeds would settle, on
hand-built evidence."""

import math

import pandas as pd
import pytest

from leadercells import stats
from leadercells.claims import verdicts as C
from leadercells.studies.robustness import settling


def _ev(claim, part, reading, holds, **kw):
    return C.part_row(claim, part, reading, "test", holds, **kw)


def test_settling_on_hand_built_evidence():
    rows = [
        # claim 1: a pair established, a pair not significant, the similar pair powered
        _ev(1, "top", C.STRICT, False), _ev(1, "top:21kPa>9.4kPa", C.REPORTED, True, estimate=3.0, p=0.001),
        _ev(1, "top:21kPa>33kPa", C.REPORTED, False, estimate=1.0, ci_low=-0.5, ci_high=2.5, p=0.3,
            min_detectable=2.0),
        _ev(1, "similar", C.STRICT, True, estimate=0.2, p=0.8, min_detectable=0.9, reference=1.0),
        _ev(1, "similar", C.WORDED, True, estimate=0.2, p=0.8),          # not a deciding row
        # claim 2: the similar pair not powered; claim 6: an ANOVA that rejects
        _ev(2, "similar", C.STRICT, False, estimate=0.2, p=0.8, min_detectable=3.0, reference=1.0),
        _ev(6, "no_change", C.STRICT, False, p=1e-4, reference=2.0),
        # claim 10: an interval below 0 (shown otherwise), one across 0; claim 9 "before" < 0
        _ev(10, "rises", C.STRICT, False, substrate="21kPa", estimate=-0.07, ci_low=-0.1, ci_high=-0.04),
        _ev(10, "rises", C.STRICT, False, substrate="33kPa", estimate=0.02, ci_low=-0.01, ci_high=0.05),
        _ev(9, "before", C.STRICT, False, substrate="33kPa", estimate=-0.01, ci_low=-0.03, ci_high=0.01),
        _ev(11, "table1", C.STRICT, True, substrate="9.4kPa", estimate=0.03, reference=0.1),
        _ev(8, "ordered", C.STRICT, None, substrate="9.4kPa"),
    ]
    st = settling.settling(pd.DataFrame(rows, columns=C.EVIDENCE_COLUMNS), n_seeds=24)
    by = {(r.claim, r.part, r.substrate): r for r in st.itertuples()}
    assert len(st) == 10                                   # the head and the worded row left out
    assert by[(1, "top:21kPa>9.4kPa", "")].outcome == "holds"
    open_pair = by[(1, "top:21kPa>33kPa", "")]
    assert not open_pair.settled and open_pair.seeds_needed == math.ceil(24 * (2.0 / 1.0) ** 2)
    assert by[(1, "similar", "")].outcome == "powered"
    assert by[(2, "similar", "")].seeds_needed == 24 * 9          # detectable 3 against 1
    assert by[(6, "no_change", "")].outcome == "differs"
    assert by[(10, "rises", "21kPa")].outcome == "shown otherwise"
    wide = by[(10, "rises", "33kPa")]
    md = stats.detectable_from_interval(-0.01, 0.05)
    assert not wide.settled and wide.detectable == pytest.approx(md)
    assert wide.seeds_needed == math.ceil(24 * (md / 0.02) ** 2)
    assert not by[(9, "before", "33kPa")].settled             # across 0: not shown otherwise
    assert by[(11, "table1", "9.4kPa")].kind == "no test"
    assert by[(8, "ordered", "9.4kPa")].kind == "not testable"
    summary = settling.claim_settling(st[st["claim"] == 1])
    assert summary["settled"] == "no" and summary["seeds_needed"] == 96
    assert summary["unsettled"] == "top:21kPa>33kPa: 96"
    assert settling.claim_settling(st[st["claim"] == 6])["settled"] == "yes"
    assert settling.claim_settling(st[st["claim"] == 11])["settled"] == "no test"
