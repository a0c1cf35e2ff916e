"""Fig. 6 (leadercells.figures.fig6): n of events and controls per lag."""
from __future__ import annotations

from testkit import eventdata
from testkit.figures import texts

from leadercells.figures import eventmaps, fig6


def test_fig6_draws_n_of_events_and_controls_per_lag():
    maps = eventdata.maps({("onset", "21kPa"): 5, ("onset", "33kPa"): 9},
                          substrates=("21kPa", "33kPa"))
    found = texts(eventmaps.figure(maps, fig6.SPEC))
    assert found.count("n = 5 onsets, 3 runs") == 4  # the four lags of 21 kPa
    assert found.count("n = 20 controls, 3 runs") == 4
    assert found.count("n = 9 onsets, 3 runs") == 4
    assert found.count("−120 min") == 2 and "0 min" not in found  # the lags of Fig 6 only
    assert any("claim 8" in t for t in found)
