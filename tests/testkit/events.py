"""Hand-built runs of the event analysis (leadercells.measure.events) with known answers:
a lattice of cells in uniform radial expansion, an onset planted on it, a division, a radial
edge around a rotating interior, and the analysis settings the tests vary."""

import numpy as np

from leadercells.measure import events as ev

SPACING = 1 / 12  # h, 5-min frames
G = 16.0


def config(**over):
    analysis = {"piv_interval": 1 / 6, "piv_grid": G, "events": {
        "leader_min_duration": 0.25, "origin_lag": 2.0, "map_radius": 100.0, "map_grid": 10.0,
        "onset_lags_min": [-120, -60, -30, -15, 0], "division_lags_min": [-60, -30, -15, 5],
        "controls_per_event": 3, "onset_control_window": 2.0, "division_control_window": 1.0,
        "edge_width": 50.0, "site_radius": 20.0, "behind_width": 40.0, "behind_depth": 80.0,
        "flow_radius": 30.0, "deep_interior": 100.0, "region_interval": 0.5, "bootstrap": 200,
        "seed": 0, **over}}
    return ev.event_config(analysis)


def lattice_run(T=40, n=16, k=0.01, name="r0"):
    """Cells at the bin centres of an n x n block (at t = 0), moving as x(t) = x_c (1 + k t):
    velocity k x_c (a uniform radial expansion, divergence 2k), displacements small enough to stay
    in their bins. The outer ring is the border loop (ranked counter-clockwise). No leaders, no
    divisions; tests switch them on."""
    c = (np.arange(n) - n / 2 + 0.5) * G
    X, Y = np.meshgrid(c, c)
    xc = np.column_stack([X.ravel(), Y.ravel()])
    N = len(xc)
    times = np.arange(T) * SPACING
    x = xc[:, 0][None, :] * (1 + k * times[:, None])
    y = xc[:, 1][None, :] * (1 + k * times[:, None])
    ring = np.flatnonzero(np.max(np.abs(xc), axis=1) > (n / 2 - 1) * G)
    rank = -np.ones(N, dtype=np.int64)
    rank[ring[np.argsort(np.arctan2(xc[ring, 1], xc[ring, 0]))]] = np.arange(ring.size)
    return ev.RunArrays(
        name=name, substrate="sub", seed=0, times=times, spacing=SPACING, ids=np.arange(N),
        parent=-np.ones(N, dtype=np.int64), birth_time=np.zeros(N), x=x, y=y,
        border=np.tile(rank >= 0, (T, 1)), border_rank=np.tile(rank, (T, 1)),
        leader=np.zeros((T, N), dtype=bool), detached=np.zeros((T, N), dtype=bool),
        H=np.where(np.tile(rank >= 0, (T, 1)), 0.0, np.nan), density=np.full((T, N), 1 / G**2),
        rho0=1 / G**2, r_cut=45.0)


def cell_at(run, x, y):
    return int(np.argmin(np.hypot(run.x[0] - x, run.y[0] - y)))


def run_with_onset(name="r0", seed_leaders=True):
    run = lattice_run(T=60, name=name)
    c = cell_at(run, 7.5 * G, 0.5 * G)
    run.leader[30:36, c] = True
    if seed_leaders:
        run.leader[50:52, cell_at(run, -7.5 * G, 0.5 * G)] = True    # a flicker within 2 h: no control
    return run, c


def disc_maps(cfg, **fields):
    """Maps (1, n, n) of the given fields as functions of (U, V), NaN elsewhere."""
    axis = ev.map_axis(cfg)
    U, V = np.meshgrid(axis, axis)
    base = {name: np.full((1,) + U.shape, np.nan) for name in ev.SAMPLED}
    for name, fn in fields.items():
        base[name] = np.asarray(fn(U, V), float)[None] * np.ones((1,) + U.shape)
    return base, U, V


def radial_edge_run(T=30, n=20):
    """The lattice of ``lattice_run`` (n x n bins of 16 um) moving outward (radially) in its outer
    three rings of bins and rotating rigidly inside: order +1 at the edge, 0 in the interior."""
    run = lattice_run(T=T, n=n)
    xc = np.column_stack([run.x[0], run.y[0]])
    ring = np.max(np.abs(xc), axis=1) > (n / 2 - 3) * G        # within 48 um of the outer row
    t = run.times[:, None]
    w = 0.02                                                   # rad/h
    ang = np.arctan2(xc[:, 1], xc[:, 0])[None, :] + np.where(ring, 0.0, w * t)
    r = np.hypot(xc[:, 0], xc[:, 1])[None, :] * np.where(ring, 1 + 0.02 * t, 1.0)
    run.x, run.y = r * np.cos(ang), r * np.sin(ang)
    return run


def with_division(run, m, frame):
    """``run`` with cell column ``m`` dividing after ``frame`` into two daughters 5 um apart."""
    T, N = run.x.shape
    run.ids = np.arange(N + 2)
    run.parent = np.concatenate([run.parent, [m, m]])
    run.birth_time = np.concatenate([run.birth_time, [(frame + 0.5) * SPACING] * 2])
    for name in ("x", "y"):
        a = getattr(run, name)
        new = np.full((T, 2), np.nan)
        new[frame + 1:] = a[frame + 1:, m][:, None] + (np.array([-2.5, 2.5]) if name == "x" else 0.0)
        a = np.concatenate([a, new], axis=1)
        a[frame + 1:, m] = np.nan
        setattr(run, name, a)
    for name in ("border", "leader", "detached"):
        setattr(run, name, np.concatenate([getattr(run, name), np.zeros((T, 2), bool)], axis=1))
    for name in ("H", "density"):
        setattr(run, name, np.concatenate([getattr(run, name), np.full((T, 2), 1 / G**2)], axis=1))
    run.border_rank = np.concatenate([run.border_rank, -np.ones((T, 2), int)], axis=1)
    return run
