"""Helpers shared by the tests (importable as ``testkit``: pyproject's pytest ``pythonpath`` puts
tests/ on sys.path): the checkout's paths, the shipped config, quiet overrides, states and
lattices. Synthetic event files: testkit.eventdata; the workflow's runners: testkit.workflow."""

import math
from pathlib import Path

import numpy as np
import yaml

from leadercells.model.state import State

#: the checkout: the first folder above this file that holds pyproject.toml (so a test file finds
#: it however deep it sits in tests/)
ROOT = next(p for p in Path(__file__).resolve().parents if (p / "pyproject.toml").is_file())
CONFIG = ROOT / "config" / "config.yaml"
#: the tests' own inputs (tiny_config.yaml, tiny_search.yaml)
DATA = ROOT / "tests" / "data"


def shipped_config() -> dict:
    """config/config.yaml as read by yaml.safe_load: a fresh dict each call, free to edit."""
    return yaml.safe_load(CONFIG.read_text())


#: a 10 um square, counter-clockwise from the origin (um)
SQUARE = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])


def circle(radius, n, centre=(0.0, 0.0), phase=0.0):
    """(n, 2) um: n points evenly spaced counter-clockwise on a circle of `radius` um about
    `centre`, the first at angle `phase` (rad)."""
    a = phase + 2 * np.pi * np.arange(n) / n
    return np.column_stack([centre[0] + radius * np.cos(a), centre[1] + radius * np.sin(a)])


def quiet_overrides(**extra):
    """Overrides that switch off noise, border forces and division (for known-answer tests)."""
    base = dict(sigma0=0.0, sigma1=0.0, Fmax=0.0, Fcable=0.0, F0=0.0, bending=False, T0=1e12)
    base.update(extra)
    return base


def state_at(x, v=None, t=0.0):
    """A State of cells at positions x (N, 2) um, velocities v (default 0) um/h, no noise, no
    parents, born at 0, at time t (h)."""
    x = np.asarray(x, float)
    n = len(x)
    return State(x=x, v=np.zeros((n, 2)) if v is None else np.asarray(v, float),
                 eta=np.zeros((n, 2)), ids=np.arange(n), parent=np.full(n, -1),
                 birth=np.zeros(n), t=t, next_id=n)


def hex_disc(spacing, radius, rotation_deg=0.0):
    """(M, 2) um: the points of a hexagonal lattice of `spacing` um (one point at the origin)
    within `radius` um of the origin, rotated by `rotation_deg` degrees."""
    n = int(radius / spacing) + 2
    i, j = np.meshgrid(np.arange(-2 * n, 2 * n + 1), np.arange(-2 * n, 2 * n + 1))
    pts = np.column_stack([spacing * (i + 0.5 * j).ravel(), spacing * math.sqrt(3) / 2 * j.ravel()])
    pts = pts[np.hypot(pts[:, 0], pts[:, 1]) <= radius + 1e-9]
    c, s = math.cos(math.radians(rotation_deg)), math.sin(math.radians(rotation_deg))
    return pts @ np.array([[c, s], [-s, c]])


def hex_patch(spacing, n=12):
    """(n * n, 2) um: n rows of n points of a hexagonal lattice of `spacing` um (odd rows offset
    by half a spacing), corner at the origin."""
    a = np.arange(n) * spacing
    X, Y = np.meshgrid(a, a * np.sqrt(3) / 2)
    X = X + (np.arange(n)[:, None] % 2) * spacing / 2
    return np.c_[X.ravel(), Y.ravel()]


def ellipse(a, b, n):
    """A counter-clockwise ellipse with semi-axes a, b (um) sampled at n points uniform in the
    parameter t: (points (n, 2) um, H (n,) 1/um, d2H/ds2 (n,) 1/um^3), H and its second derivative
    along the arc length s in closed form (convex negative, the model's sign):
    q = a^2 sin^2 t + b^2 cos^2 t, H = -ab q^(-3/2), d2H/ds2 = (3/2) ab (q'' q^-3 - 3 q'^2 q^-4) q^(-1/2).
    """
    t = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    q = a * a * np.sin(t) ** 2 + b * b * np.cos(t) ** 2
    dq = (a * a - b * b) * np.sin(2 * t)
    ddq = 2 * (a * a - b * b) * np.cos(2 * t)
    H = -a * b * q ** -1.5
    d2H = 1.5 * a * b * (ddq * q ** -3 - 3 * dq * dq * q ** -4) * q ** -0.5
    return np.c_[a * np.cos(t), b * np.sin(t)], H, d2H


def brute_sector_neighbours(xy, r_cut):
    """(N, 6): the nearest cell j of each cell i in each lab-frame sector [60 s, 60 (s + 1))
    degrees of the direction i -> j, closer than r_cut (um); -1 if none. A double loop, written
    independently of geometry.sector_neighbours."""
    n = len(xy)
    out = np.full((n, 6), -1)
    best = np.full((n, 6), np.inf)
    for i in range(n):
        for j in range(n):
            if i == j:
                continue
            dx, dy = xy[j] - xy[i]
            r = math.hypot(dx, dy)
            if r >= r_cut:
                continue
            s = int((math.degrees(math.atan2(dy, dx)) % 360.0) // 60.0)
            if r < best[i, s]:
                best[i, s], out[i, s] = r, j
    return out
