"""The plain vectorised reference step: the same model, every quantity found the obvious way.

`reference_step` is `step.step` with `plain_refresh` in place of the simulator's `refresh`:
each step a fresh k-d tree gives the pairs within r_cut, the nearest cell of each sector is
the first of its slot after one lexicographic sort, the symmetric union comes from
`np.unique`, and the border is triangulated in full (no Verlet list, no leaf order, no chunks,
no band, no cached frames). The forces, the noise, the integrator and the divisions are the
simulator's own. It serves two purposes:

* an exactness oracle: a run of `reference_step` equals a run of `step.step` byte for byte
  (tests/studies/numerics/test_reference.py), so every shortcut the fast search takes is proved to change no
  number on the knobs tested;
* the yardstick of benchmarks/step_cost.py, in two readings: with the shipped refresh
  intervals and density method (`plain_params(p)` returns p: the cost of the plain search
  alone), and as the model is written, every quantity recomputed every step
  (`plain_params(p, as_written=True)`: border every step, the exact pair-sum density every
  step; the numerics study's full scene).

Units: um, h.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from ...config.params import Params
from ...core.step import Caches, Context, step
from ...geometry import N_SECTORS
from ...geometry.sectors import OPPOSITE, rotate, sector_index
from ...model import border as border_mod
from ...model.density import local_density
from ...model.neighbours import Neighbourhood, neighbour_search, sector_frame_vectors

#: The settings under which the reference recomputes everything every step.
AS_WRITTEN = {"border_interval": 1, "border_method": "full", "density_interval": 1,
              "density_method": "pairs"}


def plain_params(p: Params, as_written: bool = False) -> Params:
    """p itself, or p with every refresh interval 1 and the exact density (`AS_WRITTEN`)."""
    return p.replace(**AS_WRITTEN) if as_written else p


def plain_neighbours(x: np.ndarray, p: Params, frame_cs=None) -> tuple[Neighbourhood, np.ndarray | None]:
    """The neighbour relation and the (N, 6) sector array (None under delaunay), found plainly.

    The pairs within r_cut from a fresh k-d tree, each pair's sector seen from both cells
    (`geometry.sector_index` in each cell's frame, as the simulator's search), the nearest per
    slot by one `np.lexsort`, the symmetric union by `np.unique` of the edge keys.
    """
    n = len(x)
    if p.neighbours == "delaunay":                   # already plain: a fresh triangulation
        nh, _, _ = neighbour_search(x, p)
        return nh, None
    pairs = cKDTree(x).query_pairs(p.r_cut, output_type="ndarray") if n > 1 else \
        np.empty((0, 2), dtype=np.intp)
    a, b = pairs[:, 0], pairs[:, 1]
    dx = x[b, 0] - x[a, 0]
    dy = x[b, 1] - x[a, 1]
    r2 = dx * dx + dy * dy
    if frame_cs is None:
        s_ab = sector_index(dx, dy)
        s_ba = OPPOSITE[s_ab]
    else:
        c, s = frame_cs
        s_ab = sector_index(*rotate(dx, dy, c[a], s[a]))
        s_ba = OPPOSITE[sector_index(*rotate(dx, dy, c[b], s[b]))]
    slot = np.concatenate([a * N_SECTORS + s_ab, b * N_SECTORS + s_ba])
    other = np.concatenate([b, a])
    d2 = np.concatenate([r2, r2])
    inside = d2 < p.r_cut * p.r_cut
    slot, other, d2 = slot[inside], other[inside], d2[inside]
    order = np.lexsort((d2, slot))                   # by slot, then by distance
    slot, other = slot[order], other[order]
    first = np.ones(len(slot), dtype=bool)
    first[1:] = slot[1:] != slot[:-1]
    sectors = np.full(n * N_SECTORS, -1, dtype=np.intp)
    sectors[slot[first]] = other[first]
    sectors = sectors.reshape(n, N_SECTORS)
    if not p.symmetric:
        return Neighbourhood.from_padded(sectors), sectors
    i = np.repeat(np.arange(n), N_SECTORS)
    j = sectors.ravel()
    ok = j >= 0
    key = np.unique(np.minimum(i[ok], j[ok]) * n + np.maximum(i[ok], j[ok]))
    return Neighbourhood.from_edges(key // n, key % n, n), sectors


def plain_refresh(state, caches: Caches, p: Params, neighbours: bool = True, clock=None):
    """`step.refresh` done plainly: same signature, same Context, nothing reused but the border
    and density between their refresh intervals (model settings, not shortcuts)."""
    lap = clock.lap if clock is not None else (lambda part: None)
    k = caches.step
    brd, rho = caches.border, caches.density
    nh, _ = plain_neighbours(state.x, p, sector_frame_vectors(p, state.v, state.sector_angle))
    lap("neighbours")
    if brd is None or k % p.border_interval == 0:
        brd = border_mod.detect_border(state.x, p.replace(border_method="full"))
    geo = border_mod.border_geometry(state.x, brd.loop, p)
    lap("border")
    if rho is None or k % p.density_interval == 0:
        rho = local_density(state.x, p)
    lap("density")
    return Caches(k, None, brd, rho, None), Context(nh, brd, geo, rho, False)


def reference_step(state, caches: Caches, params: Params, noise, clock=None):
    """`step.step` with `plain_refresh`: the plain vectorised reference step."""
    return step(state, caches, params, noise, clock, search=plain_refresh)
