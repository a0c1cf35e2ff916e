"""leadercells.measure.events.analyse: one run's samples: order by region, the followers behind a
border sample, the divergence around a division."""

import numpy as np
import pytest
from testkit.events import G, cell_at, config, lattice_run, radial_edge_run, with_division

from leadercells.measure import events as ev


def test_order_by_region_of_a_radial_edge_around_a_rotating_interior():
    run = radial_edge_run()
    cfg = config(deep_interior=60.0, edge_width=40.0)
    res = ev.analyse_run(run, cfg)
    reg = res["regions"]
    assert reg["order_edge"] == pytest.approx(1.0, abs=0.02)
    assert reg["order_deep"] == pytest.approx(0.0, abs=0.05)   # binned chords of a rotation
    assert 0.2 < reg["order_sheet"] < 0.8


def test_a_border_sample_reads_the_followers_behind_it_toward_the_inside():
    """In analyse_run, a border cell's follower density is that of the strip along its inward
    normal: on a lattice squeezed toward the centre, denser than the followers at its side."""
    run = lattice_run(T=60)
    c = cell_at(run, 7.5 * G, 0.5 * G)           # a border cell on the right: outward +x
    run.x = run.x * (1 + np.abs(run.x) / 400.0)  # denser toward the centre
    run.leader[30:36, c] = True
    cfg = config()
    s = ev.analyse_run(run, cfg)["samples"]
    on = s[(s["event"] == "onset") & (s["group"] == "event") & (s["lag"] == 0)].iloc[0]
    fd = ev.frame_data(run, 30, cfg)
    f = fd["frame"]
    centre = f["xy"][f["cols"] == c][0]
    inward = ev.follower_density_behind(f["xy"], fd["density_rel"], fd["follower"], centre,
                                        (1.0, 0.0), cfg["behind_width"], cfg["behind_depth"])
    assert on["follower_density_behind"] == pytest.approx(inward)
    near = fd["follower"] & (np.abs(f["xy"][:, 0] - centre[0]) < 40)
    assert inward > np.nanmean(fd["density_rel"][near])


def test_the_grid_free_divergence_around_a_division_in_a_uniform_expansion():
    k = 0.01
    run = lattice_run(T=60, k=k)
    run = with_division(run, cell_at(run, -2.5 * G, 1.5 * G), 20)
    s = ev.analyse_run(run, config())["samples"]
    div = s[(s["event"] == "division")]
    assert set(div["group"]) == {"event", "control", "matched"}
    # x = x_c (1 + k t): v = k x / (1 + k t), a linear field of divergence 2k / (1 + k t)
    ok = div["divergence_cells"].notna()
    t = run.times[div["frame"][ok].to_numpy(int)]
    np.testing.assert_allclose(div["divergence_cells"][ok], 2 * k / (1 + k * t), rtol=1e-9)
    assert div["divergence_cells"].notna().sum() >= 0.8 * len(div)
