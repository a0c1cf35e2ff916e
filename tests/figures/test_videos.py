"""The video renderer (leadercells.figures.videos) and the `videos:` config block
(leadercells.figures.video_plan): frames and size read back from the MP4, colour limits fixed
over the video, time stamps, atomic writes, config errors naming the key."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from testkit import eventdata

from leadercells.figures import videos

imageio = pytest.importorskip("imageio.v2")

GRID = 16.0  # um


def field(t: float, value, x0: float = -64.0, y0: float = -64.0) -> xr.Dataset:
    """A field frame (the field_frame contract) on an 8 x 8 grid of 16 um bins; every field
    equals `value` (an (8, 8) array or a number), velocity (value, 0) um/h."""
    x, y = x0 + GRID * (np.arange(8) + 0.5), y0 + GRID * (np.arange(8) + 0.5)
    v = np.broadcast_to(np.asarray(value, float), (8, 8)).copy()
    names = ("speed", "divergence", "vorticity", "order", "density_rel", "vx")
    data = {name: (("y", "x"), v) for name in names}
    data["vy"] = (("y", "x"), np.zeros((8, 8)))
    return xr.Dataset(data, coords={"x": x, "y": y}, attrs={"time": t, "centre_x": 0.0,
                                                               "centre_y": 0.0})


def halves(t: float, right: float) -> xr.Dataset:
    """0 on the left half (x < 0), `right` on the right half."""
    v = np.zeros((8, 8))
    v[:, 4:] = right
    return field(t, v)


def test_quantities_match_the_config_choices():
    """The schema's quantity enum (the one list a config is checked against) is what the
    renderer can draw."""
    from leadercells.planning.schema import sub_schema

    enum = sub_schema("videos")["additionalProperties"]["properties"]["quantity"]["enum"]
    assert set(videos.QUANTITIES) == set(enum)


def test_render_writes_every_frame_at_the_stated_size(tmp_path):
    frames = [field(0.25 * k, float(k)) for k in range(5)]
    out = tmp_path / "v.mp4"
    info = videos.render(frames, out, "speed", fps=5, title="test")
    reader = imageio.get_reader(out)
    assert reader.count_frames() == 5 == info["n_frames"]
    assert reader.get_meta_data()["size"] == (640, 560) == (info["width"], info["height"])
    assert reader.get_meta_data()["fps"] == 5
    assert 0 < out.stat().st_size == info["bytes"] < 20e6
    assert not list(tmp_path.glob(".*tmp*"))


def _pixel(drawer, x, y):
    """Row, column of the image pixel at data point (x, y) um."""
    px, py = drawer.ax.transData.transform((x, y))
    return int(drawer.fig.bbox.height - py), int(px)


def test_colour_limits_are_fixed_over_the_video(tmp_path):
    # frame A: 0 | 1, frame B: 0 | 2. With limits per frame, A's 1 would take B's 2's colour.
    frames = [halves(0.0, 1.0), halves(0.5, 2.0)]
    clim = videos.colour_limits(frames, "density_rel")
    assert clim[0] == pytest.approx(0.0) and clim[1] == pytest.approx(2.0)
    drawer = videos.FrameDrawer("density_rel", clim, videos.view_limits(frames))
    a, b = (drawer.draw(f).astype(int) for f in frames)
    left, right = _pixel(drawer, -30.0, 0.0), _pixel(drawer, 30.0, 0.0)
    assert np.abs(a[left] - b[left]).max() == 0  # 0 has one colour in both frames
    assert np.abs(a[right] - b[right]).max() > 60  # 1 and 2 differ
    # the MP4 holds the same frames (within the codec's error)
    info = videos.render(frames, tmp_path / "v.mp4", "density_rel", fps=2)
    assert info["clim"] == pytest.approx(clim)
    read = [np.asarray(f, int) for f in imageio.get_reader(tmp_path / "v.mp4")]
    for drawn, back in zip((a, b), read):
        for pix in (left, right):
            assert np.abs(drawn[pix] - back[pix]).max() < 25
    assert np.abs(read[0][right] - read[1][right]).max() > 60


def test_order_keeps_its_natural_limits_and_vorticity_is_symmetric():
    frames = [field(0.0, 0.2), field(0.1, 0.3)]
    assert videos.colour_limits(frames, "order") == (-1.0, 1.0)
    low, high = videos.colour_limits(frames, "vorticity")
    assert low == -high and high == pytest.approx(0.3)


def test_each_frame_has_its_time_stamp_units_arrows_and_leaders():
    frames = [field(1.5, 1.0)]
    drawer = videos.FrameDrawer("speed", (0.0, 2.0), videos.view_limits(frames), arrows=True,
                                arrow_speed=1.0, arrow_stride=2)
    cells = {"xy": np.array([[0.0, 0.0], [10.0, 5.0], [20.0, 20.0]]),
             "leader": np.array([False, True, True])}
    drawer.draw(frames[0], cells)
    assert drawer.stamp.get_text() == "t =  1.50 h"
    assert drawer.fig.axes[1].get_ylabel() == "speed |v| (µm/h)"  # the colour bar
    assert drawer.quiver.N == 16  # every second bin of 8 x 8
    assert np.allclose(drawer.leaders.get_offsets(), [[10.0, 5.0], [20.0, 20.0]])
    drawer.draw(field(2.0, 1.0))
    assert drawer.stamp.get_text() == "t =  2.00 h" and len(drawer.leaders.get_offsets()) == 0


def test_a_failed_render_leaves_no_file(tmp_path):
    out = tmp_path / "v.mp4"
    broken = [field(0.0, 1.0), field(0.1, 1.0).drop_vars("order")]
    with pytest.raises(KeyError):
        videos.render(broken, out, "order")
    assert not out.exists() and not list(tmp_path.iterdir())


@pytest.mark.parametrize("kwargs, match", [
    (dict(quantity="curl"), "quantity must be one of"),
    (dict(fps=0), "fps must be a positive integer"),
    (dict(frames=[]), "no field frames"),
    (dict(cells=[{"xy": np.zeros((0, 2)), "leader": np.zeros(0, bool)}] * 3), "3 cell frames for 2"),
])
def test_bad_arguments_are_refused_before_writing(tmp_path, kwargs, match):
    args = dict(frames=[field(0.0, 1.0), field(0.1, 1.0)], out_mp4=tmp_path / "v.mp4",
                quantity="order")
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        videos.render(**args)
    assert not list(tmp_path.iterdir())


def fake_field_frame(calls):
    def field_frame(ds, t, piv_interval, piv_grid):
        calls.append((t, piv_interval, piv_grid))
        return field(t, 0.5, x0=-128.0, y0=-128.0)
    return field_frame


def test_a_run_gives_one_frame_per_record_from_piv_interval_on(tmp_path):
    run = eventdata.run(n_frames=13, dt=1 / 12)  # 0 .. 1 h; cell 0 a leader from 1/3 h
    calls = []
    frames, cells = videos.run_frames(run, 1 / 6, 16.0, fake_field_frame(calls))
    assert [c[0] for c in calls] == pytest.approx(np.arange(2, 13) / 12)
    assert all(c[1:] == (1 / 6, 16.0) for c in calls)
    assert [int(c["leader"].sum()) for c in cells] == [0, 0] + [1] * 9
    k = 4 - 2
    assert np.allclose(cells[k]["xy"][cells[k]["leader"]], [[80.0 + 12.0 * 4 / 12, 0.0]], atol=1e-4)
    info = videos.make(run, tmp_path / "v.mp4", "order", piv_interval=1 / 6, piv_grid=16.0,
                       fps=4, leaders=True, field_frame=fake_field_frame([]))
    assert info["n_frames"] == 11 == imageio.get_reader(tmp_path / "v.mp4").count_frames()


# ---------------------------------------------------------------------------------- videos:


