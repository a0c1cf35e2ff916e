"""Fig. 5 (leadercells.figures.fig5) from small synthetic onset tables and runs."""
from __future__ import annotations

import matplotlib.colors as mcolors
import pytest
from testkit import eventdata
from testkit.figures import is_pdf, is_png

from leadercells.figures import fig5


def test_fig5_writes_png_and_pdf(tmp_path):
    runs = [eventdata.run("21kPa", 0), eventdata.run("9.4kPa", 0)]
    png, pdf = tmp_path / "fig5.png", tmp_path / "fig5.pdf"
    fig5.make(eventdata.onsets(), runs, png, pdf)
    assert is_png(png) and is_pdf(pdf)


def _lines_of(ax, colour):
    return [line for line in ax.get_lines()
            if mcolors.same_color(line.get_color(), colour) and line.get_linestyle() == "-"
            and len(line.get_xdata()) > 2]


@pytest.mark.parametrize("origin, before, after", [("border", "black", "#2ca02c"),  # green
                                                    ("interior", "#1f77b4", "#d62728")])  # blue, red
def test_fig5_splits_each_trajectory_at_the_onset_in_the_origin_colours(origin, before, after):
    table = eventdata.onsets()
    table["origin"] = origin
    fig = fig5.figure(table, [eventdata.run("21kPa", 0)])
    ax = fig.axes[0]
    (b,), (a,) = _lines_of(ax, before), _lines_of(ax, after)
    assert len(b.get_xdata()) == 5 and len(a.get_xdata()) == 9  # frames 0-4 and 4-12, onset 4/12 h
    assert b.get_xdata()[-1] == a.get_xdata()[0]  # joined at the onset position


def test_fig5_counts_leaders_once_and_all_runs_in_the_tortuosity():
    rows = eventdata.onsets().to_dict("records")
    again = dict(rows[0], onset_time=0.75, tortuosity=9.0)  # the same cell leads a second time
    other = dict(rows[0], run="21kPa_seed1", seed=1, origin="interior", tortuosity=2.0)
    table = eventdata.onsets([rows[0], again, other])
    fig = fig5.figure(table, [eventdata.run("21kPa", 0), eventdata.run("21kPa", 1)])
    ticks = [t.get_text() for t in fig.axes[-1].get_xticklabels()]
    assert ticks == ["21 kPa\nn = 2 (2 runs)\nborder-origin 50 %"]
    assert fig.axes[0].get_title().startswith("21 kPa, seed 0: 1 leaders")
    assert fig5.leaders(table)["tortuosity"].tolist() == [1.0, 2.0]  # first onset's row kept


def test_fig5_substrate_without_onsets_says_so():
    fig = fig5.figure(eventdata.onsets(), [eventdata.run("9.4kPa", 0), eventdata.run("21kPa", 0)])
    assert fig.axes[0].get_title().startswith("9.4 kPa")
    assert "no leader onsets" in [t.get_text() for t in fig.axes[0].texts]
    assert "no leader onsets" not in [t.get_text() for t in fig.axes[1].texts]
    ticks = [t.get_text() for t in fig.axes[-1].get_xticklabels()]
    assert ticks[0] == "9.4 kPa\nn = 0 (0 runs)\nno events"
    # and no onsets at all
    fig5.figure(eventdata.onsets([]), [eventdata.run("21kPa", 0)])


def test_fig5_refuses_a_table_without_the_columns_it_reads():
    with pytest.raises(ValueError, match="tortuosity"):
        fig5.figure(eventdata.onsets().drop(columns="tortuosity"), [eventdata.run()])
    bad = eventdata.onsets()
    bad["origin"] = "edge"
    with pytest.raises(ValueError, match="edge"):
        fig5.figure(bad, [eventdata.run()])
