"""Figs 5-8 from small synthetic event files (tests/eventdata.py): files written, the right n
drawn, maps drawn the right way up, empty inputs as "no events" panels, bad input refused."""

from __future__ import annotations

import matplotlib.colors as mcolors
import numpy as np
import pandas as pd
import pytest
from matplotlib.image import AxesImage
from matplotlib.text import Text
from testkit import eventdata

from leadercells.figures import eventmaps, fig5, fig6, fig7, fig8


def texts(fig) -> list[str]:
    return [t.get_text() for t in fig.findobj(Text)]


def is_png(path) -> bool:
    data = open(path, "rb").read()
    return len(data) > 1000 and data[:8] == b"\x89PNG\r\n\x1a\n"


def is_pdf(path) -> bool:
    return open(path, "rb").read()[:5] == b"%PDF-"


# ---------------------------------------------------------------------------------- Figs 6-8


def test_event_map_figure_writes_png_and_pdf(tmp_path):
    # Figs 6-8 share eventmaps.make; Fig 7 (with arrows) stands for all three, from a file
    maps = tmp_path / "maps.nc"
    eventdata.maps(substrates=("21kPa",)).to_netcdf(maps)
    png, pdf = tmp_path / "f.png", tmp_path / "f.pdf"
    assert fig7.make(maps, png, pdf) == [str(png), str(pdf)]
    assert is_png(png) and is_pdf(pdf)
    assert not list(tmp_path.glob(".*tmp*"))


def test_fig6_draws_n_of_events_and_controls_per_lag():
    maps = eventdata.maps({("onset", "21kPa"): 5, ("onset", "33kPa"): 9},
                          substrates=("21kPa", "33kPa"))
    found = texts(eventmaps.figure(maps, fig6.SPEC))
    assert found.count("n = 5 onsets, 3 runs") == 4  # the four lags of 21 kPa
    assert found.count("n = 20 controls, 3 runs") == 4
    assert found.count("n = 9 onsets, 3 runs") == 4
    assert found.count("−120 min") == 2 and "0 min" not in found  # the lags of Fig 6 only
    assert any("claim 8" in t for t in found)


def test_fig7_counts_divisions_at_its_own_lags():
    maps = eventdata.maps({("division", "21kPa"): 3}, substrates=("21kPa",))
    found = texts(eventmaps.figure(maps, fig7.SPEC))
    assert found.count("n = 3 divisions, 3 runs") == 4
    assert [t for t in found if t.endswith(" min")] == ["−60 min", "−30 min", "−15 min", "+5 min"]


def test_maps_are_drawn_outward_up_with_the_event_values():
    maps = eventdata.maps(substrates=("21kPa",))
    fig = eventmaps.figure(maps, fig6.SPEC)
    images = [im for im in fig.findobj(AxesImage)]
    assert len(images) == 12  # 3 rows x 4 lags
    expected = maps["order"].sel(event="onset", substrate="21kPa", lag=-60.0, group="event")
    expected = expected.transpose("v", "u").values
    means = [im for im in images if np.allclose(np.ma.filled(im.get_array(), np.nan), expected,
                                                equal_nan=True)]
    assert len(means) == 4  # the event-mean row: one image per lag
    im = means[0]
    assert im.origin == "lower" and im.get_extent()[2] < im.get_extent()[3]
    # the known gradient: 0.4 + v/100, so the top row (v = +100 um, outward) holds 1.4
    assert im.get_array()[-1, 10] == pytest.approx(1.4)
    assert im.get_array()[0, 10] == pytest.approx(-0.6)


def test_one_colour_scale_per_figure_centred_where_the_spec_says():
    maps = eventdata.maps(substrates=("21kPa", "33kPa"))
    limits = {im.get_clim() for im in eventmaps.figure(maps, fig7.SPEC).findobj(AxesImage)}
    assert len(limits) == 1
    low, high = limits.pop()
    assert low == pytest.approx(-high) and high > 0.05  # divergence: symmetric about 0
    limits = {im.get_clim() for im in eventmaps.figure(maps, fig8.SPEC).findobj(AxesImage)}
    assert len(limits) == 1  # density: the 2nd-98th percentile of every drawn value
    values = np.concatenate([maps[name].sel(event="onset", lag=[-120.0, -60.0, -30.0, -15.0])
                             .values.ravel() for name in ("density_rel", "example_density_rel")])
    assert limits.pop() == pytest.approx(tuple(np.nanpercentile(values, [2, 98])))
    limits = {im.get_clim() for im in eventmaps.figure(maps, fig6.SPEC).findobj(AxesImage)}
    assert limits == {(-1.0, 1.0)}


def test_a_substrate_without_onsets_gets_no_events_panels():
    maps = eventdata.maps({("onset", "9.4kPa"): 0}, substrates=("9.4kPa", "21kPa"))
    found = texts(eventmaps.figure(maps, fig6.SPEC))
    assert found.count(eventmaps.NO_EVENTS) == 12  # the 9.4 kPa block: 3 rows x 4 lags
    assert found.count("n = 0 onsets, 0 runs") == 4
    assert found.count("n = 7 onsets, 3 runs") == 4
    # an example chosen, but no field value in its disc at one lag: "no data", not "no events"
    maps["example_order"].loc[dict(event="onset", substrate="21kPa", lag=-30.0)] = np.nan
    found = texts(eventmaps.figure(maps, fig6.SPEC))
    assert found.count(eventmaps.NO_DATA) == 1 and found.count(eventmaps.NO_EVENTS) == 12
    # nothing anywhere (a tiny run without leaders): every panel says so, no colour bar
    empty = eventdata.maps({(e, s): 0 for e in ("onset", "division") for s in ("21kPa",)},
                           substrates=("21kPa",))
    fig = eventmaps.figure(empty, fig8.SPEC)
    assert texts(fig).count(eventmaps.NO_EVENTS) == 12 and not fig.findobj(AxesImage)


def test_the_event_table_difference_is_printed_under_the_average():
    maps = eventdata.maps(substrates=("21kPa",))
    table = pd.DataFrame([
        dict(substrate="21kPa", event="onset", lag_min=-60.0, quantity="order_100um",
             event_mean=0.5, control_mean=0.25, difference=0.25, ci_low=0.1, ci_high=0.4,
             n_events=7, n_runs=3),
        dict(substrate="21kPa", event="onset", lag_min=-60.0, quantity="density_behind",
             event_mean=1.1, control_mean=1.0, difference=0.1, ci_low=0.0, ci_high=0.2,
             n_events=7, n_runs=3)])
    found = texts(eventmaps.figure(maps, fig6.SPEC, table))
    assert sum("Δ = +0.250 [0.100, 0.400]" in t for t in found) == 1
    assert not any("+0.100 [" in t for t in found)  # another quantity's row


def test_bad_maps_are_refused_naming_what_is_wrong():
    maps = eventdata.maps(substrates=("21kPa",))
    with pytest.raises(ValueError, match="'lag'"):
        eventmaps.load_maps(maps.rename(lag="lag_min"))
    with pytest.raises(ValueError, match=r"no lag\(s\) \[-120.0\]"):
        eventmaps.figure(maps.drop_sel(lag=-120.0), fig6.SPEC)
    with pytest.raises(ValueError, match="n_runs"):
        eventmaps.load_maps(maps.drop_vars("n_runs"))


# ---------------------------------------------------------------------------------- Fig 5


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

