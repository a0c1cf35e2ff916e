"""leadercells.measure.events.frame: the event frame (outward up), the binned samples, the
outward directions of border and interior cells."""

import numpy as np
import pandas as pd
import pytest
from testkit.events import G, cell_at, config, lattice_run

from leadercells.measure import events as ev


def test_event_frame_puts_a_cell_moving_outward_at_the_centre_pointing_up():
    k = 0.01
    run = lattice_run(k=k)
    c = cell_at(run, 3.5 * G, 0.5 * G)     # an interior cell right of the centre: r_hat ~ +x
    samples = pd.DataFrame({"event": ["division"], "col": [c], "frame": [20]})
    cfg = config()
    maps = ev.sample_maps(run, samples, cfg)
    axis = ev.map_axis(cfg)
    mid = np.flatnonzero(axis == 0)[0]
    r = np.hypot(run.x[20, c], run.y[20, c])
    # at the centre the velocity k x_c (x_c the bin centre) points along v (up) only
    assert maps["vy"][0, mid, mid] == pytest.approx(k * np.hypot(3.5, 0.5) * G, rel=1e-4)
    assert abs(maps["vx"][0, mid, mid]) < 1e-3 * k * r + 1e-6
    # the velocity component along v grows with v: k (r + v) up the map (bins of 16 um)
    assert maps["vy"][0, mid + 5, mid] > maps["vy"][0, mid, mid] > maps["vy"][0, mid - 5, mid]
    # divergence of the expansion, 2k, everywhere inside the sheet; NaN outside the disc
    inside = np.isfinite(maps["divergence"][0])
    np.testing.assert_allclose(maps["divergence"][0][inside], 2 * k, rtol=1e-3)
    assert np.isnan(maps["divergence"][0, 0, 0])   # corner of the map: beyond 100 um
    pts, e_u, e_v = ev.event_frame((1.0, 2.0), (0.0, 3.0), np.array([-10.0, 0.0, 10.0]))
    np.testing.assert_allclose(e_v, [0, 1])
    np.testing.assert_allclose(e_u, [1, 0])
    np.testing.assert_allclose(pts[2, 1], [1.0, 12.0])   # v = +10: up
    np.testing.assert_allclose(pts[1, 2], [11.0, 2.0])   # u = +10: right


def test_sample_bins_picks_the_containing_bin():
    field = np.arange(6.0).reshape(2, 3)
    pts = np.array([[0.5, 0.5], [2.9, 1.1], [-0.1, 0.0], [1.0, 2.0]]) * G
    np.testing.assert_array_equal(ev.sample_bins(field, (0.0, 0.0), G, pts)[:2], [0.0, 5.0])
    assert np.isnan(ev.sample_bins(field, (0.0, 0.0), G, pts)[2:]).all()


def test_outward_directions_point_out_of_the_sheet():
    run = lattice_run()
    f = run.frame(5)
    out = ev.outward_directions(f, (0.0, 0.0))
    # border cells: the loop's outward normal; an interior cell: r_hat from the centre
    for x, y, want in ((7.5, 0.5, (1, 0)), (-7.5, 0.5, (-1, 0)), (0.5, 7.5, (0, 1)),
                       (3.5, 0.5, np.array([3.5, 0.5]) / np.hypot(3.5, 0.5))):
        c = cell_at(run, x * G, y * G)
        i = int(np.flatnonzero(f["cols"] == c)[0])
        np.testing.assert_allclose(out[i], want, atol=1e-9)
