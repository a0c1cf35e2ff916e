"""Fig. 7 (leadercells.figures.fig7): divisions counted at its own lags."""
from __future__ import annotations

from testkit import eventdata
from testkit.figures import texts

from leadercells.figures import eventmaps, fig7


def test_fig7_counts_divisions_at_its_own_lags():
    maps = eventdata.maps({("division", "21kPa"): 3}, substrates=("21kPa",))
    found = texts(eventmaps.figure(maps, fig7.SPEC))
    assert found.count("n = 3 divisions, 3 runs") == 4
    assert [t for t in found if t.endswith(" min")] == ["−60 min", "−30 min", "−15 min", "+5 min"]
