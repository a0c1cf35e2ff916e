"""Figs 5-8 from small synthetic event files (tests/eventdata.py): files written, the right n
drawn, maps drawn the right way up, empty inputs as "no events" panels, bad input refused."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from matplotlib.image import AxesImage
from testkit import eventdata
from testkit.figures import is_pdf, is_png, texts

from leadercells.figures import eventmaps, fig6, fig7, fig8

# ---------------------------------------------------------------------------------- Figs 6-8


def test_event_map_figure_writes_png_and_pdf(tmp_path):
    # Figs 6-8 share eventmaps.make; Fig 7 (with arrows) stands for all three, from a file
    maps = tmp_path / "maps.nc"
    eventdata.maps(substrates=("21kPa",)).to_netcdf(maps)
    png, pdf = tmp_path / "f.png", tmp_path / "f.pdf"
    assert fig7.make(maps, png, pdf) == [str(png), str(pdf)]
    assert is_png(png) and is_pdf(pdf)
    assert not list(tmp_path.glob(".*tmp*"))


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


