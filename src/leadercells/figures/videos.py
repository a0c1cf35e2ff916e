"""The supplementary videos: one field of the monolayer over a run, written as an MP4.

A video is drawn from a sequence of *field frames*, each an ``xarray.Dataset`` as returned by
``leadercells.measure.fields.field_frame``: dims (y, x) with coordinates in um, variables ``vx``,
``vy``, ``speed`` (um/h), ``divergence``, ``vorticity`` (1/h), ``order``, ``density_rel`` (1), and
attrs ``time`` (h). Optionally each frame comes with its cells: a dict with ``xy`` (M, 2) um and
``leader`` (M,) bool (the leaders are marked in magenta).

The colour limits and the axis extent are fixed over the whole video (taken from all frames before
the first one is drawn), so a colour means the same value in every frame. One matplotlib figure
is built once, its static part (axes, ticks, colour bar) drawn once, and only the field, arrows,
leaders and time stamp are redrawn frame by frame; the RGB frames are piped to ffmpeg by
imageio (H.264, yuv420p) into a temporary file that is renamed onto the target when complete.
"""

from __future__ import annotations

import contextlib
import os
import time as _time
from collections.abc import Callable, Iterable, Sequence

import matplotlib
import matplotlib.figure
import numpy as np
import xarray as xr
from matplotlib.backends.backend_agg import FigureCanvasAgg

from ..core.io import atomic_write
from . import style

#: quantity -> (colour-bar label with units, colour map, limit rule)
QUANTITIES = {
    "vorticity": ("vorticity ω (1/h)", "RdBu_r", "symmetric"),
    "divergence": ("divergence ∇·v (1/h)", "RdBu_r", "symmetric"),
    "order": ("order parameter v̂·r̂ (1)", "RdBu_r", (-1.0, 1.0)),
    "density_rel": ("relative density ρ/ρ0 (1)", "viridis", "range"),
    "speed": ("speed |v| (µm/h)", "viridis", "range"),
}

FIGSIZE = (6.4, 5.6)  # inches; at DPI 100 a 640 x 560 frame, both multiples of 16 (H.264 blocks)
DPI = 100


def _check_quantity(quantity: str) -> None:
    if quantity not in QUANTITIES:
        raise ValueError(f"video quantity must be one of {sorted(QUANTITIES)}, got {quantity!r}")


def colour_limits(frames: Sequence[xr.Dataset], quantity: str) -> tuple[float, float]:
    """Fixed colour limits of ``quantity`` over all frames.

    order: (-1, 1); vorticity, divergence: symmetric at the 98th percentile of |value|; density_rel,
    speed: the 1st to 99th percentile. Falls back to (-1, 1) or (0, 1) when no value is finite.
    """
    _check_quantity(quantity)
    rule = QUANTITIES[quantity][2]
    if not isinstance(rule, str):
        return rule
    values = np.concatenate([np.asarray(f[quantity].values, float).ravel() for f in frames]
                            or [np.empty(0)])
    values = values[np.isfinite(values)]
    if rule == "symmetric":
        top = float(np.percentile(np.abs(values), 98)) if values.size else 0.0
        top = top if top > 0 else 1.0
        return -top, top
    if not values.size:
        return 0.0, 1.0
    lo, hi = (float(v) for v in np.percentile(values, [1, 99]))
    return (lo, hi) if hi > lo else (lo - 0.5, lo + 0.5)


def _grid_step(coord: np.ndarray) -> float:
    d = np.diff(np.asarray(coord, float))
    return float(np.median(d)) if d.size else 1.0


def _extent(frame: xr.Dataset) -> tuple[float, float, float, float]:
    """imshow extent (left, right, bottom, top) um of a frame's cell-centred grid."""
    x, y = np.asarray(frame["x"].values, float), np.asarray(frame["y"].values, float)
    dx, dy = _grid_step(x), _grid_step(y)
    return x[0] - dx / 2, x[-1] + dx / 2, y[0] - dy / 2, y[-1] + dy / 2


def view_limits(frames: Sequence[xr.Dataset], cells: Sequence[dict] | None = None,
                pad: float = 20.0) -> tuple[float, float, float, float]:
    """One square window (xmin, xmax, ymin, ymax) um holding every frame's grid and cells."""
    boxes = [_extent(f) for f in frames]
    xs = [b[0] for b in boxes] + [b[1] for b in boxes]
    ys = [b[2] for b in boxes] + [b[3] for b in boxes]
    for c in cells or ():
        xy = np.asarray(c["xy"], float).reshape(-1, 2)
        xy = xy[np.isfinite(xy).all(axis=1)]
        if xy.size:
            xs += [xy[:, 0].min(), xy[:, 0].max()]
            ys += [xy[:, 1].min(), xy[:, 1].max()]
    cx, cy = (min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2
    half = max(max(xs) - min(xs), max(ys) - min(ys)) / 2 + pad
    return cx - half, cx + half, cy - half, cy + half


class FrameDrawer:
    """One figure for a whole video; :meth:`draw` updates its artists and returns the RGB frame.

    quantity: a key of :data:`QUANTITIES`; clim: fixed (low, high) colour limits; limits: the fixed
    (xmin, xmax, ymin, ymax) um window; arrows: draw the velocity (vx, vy) as arrows at every
    ``arrow_stride``-th grid point, an arrow of speed ``arrow_speed`` um/h as long as the spacing
    of the arrows (``arrow_stride`` grid steps).
    """

    def __init__(self, quantity: str, clim: tuple[float, float], limits, *, title: str = "",
                 arrows: bool = False, arrow_speed: float = 1.0, arrow_stride: int = 2,
                 figsize=FIGSIZE, dpi: int = DPI):
        _check_quantity(quantity)
        self.quantity, self.arrows, self.stride = quantity, arrows, max(1, int(arrow_stride))
        self.arrow_speed = arrow_speed if arrow_speed > 0 else 1.0
        label, cmap, _ = QUANTITIES[quantity]
        with style.style():
            self.fig = matplotlib.figure.Figure(figsize=figsize, dpi=dpi)
            self.canvas = FigureCanvasAgg(self.fig)
            ax = self.ax = self.fig.add_axes((0.10, 0.08, 0.70, 0.84))
            cax = self.fig.add_axes((0.84, 0.08, 0.03, 0.84))
            cmap = matplotlib.colormaps[cmap].with_extremes(bad=(0, 0, 0, 0))  # no cells: grey axes
            self.image = ax.imshow(np.full((2, 2), np.nan), origin="lower", cmap=cmap,
                                   vmin=clim[0], vmax=clim[1], interpolation="nearest",
                                   extent=limits, animated=True)
            ax.set_facecolor("0.88")
            self.fig.colorbar(self.image, cax=cax, label=label)
            ax.set_xlim(limits[0], limits[1])
            ax.set_ylim(limits[2], limits[3])
            ax.set_aspect("equal")
            ax.set_xlabel("x (µm)")
            ax.set_ylabel("y (µm)")
            ax.set_title(title)
            self.stamp = ax.text(0.02, 0.97, "", transform=ax.transAxes, ha="left", va="top",
                                 fontsize=11, fontweight="bold",
                                 bbox=dict(facecolor="white", alpha=0.8, edgecolor="none"),
                                 animated=True)
            self.leaders = ax.scatter(np.empty(0), np.empty(0), s=28, facecolor=style.LEADER_COLOR,
                                      edgecolor="black", linewidth=0.5, zorder=4,
                                      label="leader cells", animated=True)
            self.quiver = None
            # The static part (axes, ticks, colour bar, title) is drawn once; each frame restores
            # it and draws only the animated artists on top (text drawing is most of the cost).
            self.canvas.draw()
            self.background = self.canvas.copy_from_bbox(self.fig.bbox)

    def draw(self, frame: xr.Dataset, cells: dict | None = None) -> np.ndarray:
        """Draw one field frame (and its cells); returns the frame as (H, W, 3) uint8."""
        self.image.set_data(np.ma.masked_invalid(np.asarray(frame[self.quantity].values, float)))
        self.image.set_extent(_extent(frame))
        if self.arrows:
            self._draw_arrows(frame)
        xy = np.empty((0, 2))
        if cells is not None:
            pos = np.asarray(cells["xy"], float).reshape(-1, 2)
            xy = pos[np.asarray(cells["leader"], bool)]
        self.leaders.set_offsets(xy)
        self.stamp.set_text(f"t = {float(frame.attrs['time']):5.2f} h")
        self.canvas.restore_region(self.background)
        for artist in (self.image, self.quiver, self.leaders, self.stamp):
            if artist is not None:
                self.ax.draw_artist(artist)
        return np.asarray(self.canvas.buffer_rgba())[..., :3].copy()

    def _draw_arrows(self, frame: xr.Dataset) -> None:
        if self.quiver is not None:
            self.quiver.remove()
        s = self.stride
        x, y = np.asarray(frame["x"].values, float)[::s], np.asarray(frame["y"].values, float)[::s]
        vx = np.asarray(frame["vx"].values, float)[::s, ::s]
        vy = np.asarray(frame["vy"].values, float)[::s, ::s]
        X, Y = np.meshgrid(x, y)
        ok = np.isfinite(vx) & np.isfinite(vy)
        step = _grid_step(frame["x"].values) * s
        self.quiver = self.ax.quiver(X[ok], Y[ok], vx[ok], vy[ok], angles="xy", scale_units="xy",
                                     scale=self.arrow_speed / step, width=0.0025, color="black",
                                     zorder=3, animated=True)


def render(frames: Iterable[xr.Dataset], out_mp4, quantity: str, *,
           cells: Iterable[dict] | None = None, arrows: bool = False, fps: int = 12,
           title: str = "", clim: tuple[float, float] | None = None, dpi: int = DPI) -> dict:
    """Write the field frames as an MP4 (atomically: a temporary file renamed onto ``out_mp4``).

    frames: field frames in time order; cells: one dict (``xy``, ``leader``) per frame, or None;
    quantity: a key of :data:`QUANTITIES`; arrows: velocity arrows over the field; fps: frames per
    second of the video; clim: colour limits, default :func:`colour_limits` over all frames.
    Returns {path, n_frames, width, height (pixels), clim, seconds (render wall time), bytes}.
    """
    import imageio.v2 as imageio  # with the imageio-ffmpeg plugin

    _check_quantity(quantity)
    if not (isinstance(fps, (int, np.integer)) and fps > 0):
        raise ValueError(f"video fps must be a positive integer, got {fps!r}")
    start = _time.perf_counter()
    frames = list(frames)
    if not frames:
        raise ValueError(f"{out_mp4}: no field frames to render")
    cells = None if cells is None else list(cells)
    if cells is not None and len(cells) != len(frames):
        raise ValueError(f"{len(cells)} cell frames for {len(frames)} field frames")
    clim = tuple(float(c) for c in (clim or colour_limits(frames, quantity)))
    speed = np.concatenate([np.asarray(f["speed"].values, float).ravel() for f in frames])
    speed = speed[np.isfinite(speed)]
    drawer = FrameDrawer(quantity, clim, view_limits(frames, cells), title=title, arrows=arrows,
                         arrow_speed=float(np.percentile(speed, 98)) if speed.size else 1.0,
                         dpi=dpi)

    shape = {}

    def write(tmp):
        writer = imageio.get_writer(tmp, format="FFMPEG", mode="I", fps=int(fps), codec="libx264",
                                    pixelformat="yuv420p", quality=7, macro_block_size=16,
                                    ffmpeg_log_level="error")
        # Closed here even on an error (imageio's own __exit__ leaves that to garbage collection,
        # and ffmpeg would then write the file after the temporary was removed).
        try:
            for k, frame in enumerate(frames):
                image = drawer.draw(frame, None if cells is None else cells[k])
                writer.append_data(image)
                shape["hw"] = image.shape[:2]
        except BaseException:
            with contextlib.suppress(Exception):
                writer.close()
            raise
        writer.close()

    path = str(atomic_write(out_mp4, write))
    return {"path": path, "n_frames": len(frames), "width": shape["hw"][1],
            "height": shape["hw"][0], "clim": clim,
            "seconds": _time.perf_counter() - start, "bytes": os.path.getsize(path)}


def run_frames(ds: xr.Dataset, piv_interval: float, piv_grid: float,
               field_frame: Callable | None = None) -> tuple[list[xr.Dataset], list[dict]]:
    """Field frames and cells of every frame of a run from ``piv_interval`` h on.

    ds: a run Dataset (docs/netcdf.md); field_frame: ``f(ds, t, piv_interval, piv_grid)``, default
    ``leadercells.measure.fields.field_frame``. Returns (frames, cells), cells as ``{xy, leader}``.
    """
    from ..measure import observables

    if field_frame is None:
        from ..measure.fields import field_frame
    times = observables.frame_times(ds)
    frames, cells = [], []
    for t in times[times >= times[0] + piv_interval - 1e-9]:
        frames.append(field_frame(ds, float(t), piv_interval, piv_grid))
        snap = observables.frame(ds, float(t))
        cells.append({"xy": snap["xy"], "leader": snap["leader"]})
    return frames, cells


def make(run, out_mp4, quantity: str, *, piv_interval: float, piv_grid: float, fps: int = 12,
         arrows: bool = False, leaders: bool = False, field_frame: Callable | None = None) -> dict:
    """Write the video of one run (path or Dataset, docs/netcdf.md): ``quantity`` over every frame
    from ``piv_interval`` h on, with velocity arrows and/or the leaders marked. Returns what
    :func:`render` returns."""
    from ..core.io import read_dataset

    _check_quantity(quantity)
    ds = run if isinstance(run, xr.Dataset) else read_dataset(run)
    frames, cells = run_frames(ds, piv_interval, piv_grid, field_frame)
    label = QUANTITIES[quantity][0]
    parts = [label.split(" (")[0]] + (["PIV velocity arrows"] if arrows else []) \
        + (["leaders magenta"] if leaders else [])
    title = (f"{style.level_tick(str(ds.attrs.get('substrate', '?')), 'substrate')}, seed "
             f"{ds.attrs.get('seed', '?')}: " + ", ".join(parts))
    return render(frames, out_mp4, quantity, cells=cells if leaders else None, arrows=arrows,
                  fps=fps, title=title)
