"""The monolayer border (docs/model.md section 4): loop, curvature H, normals, detached cells."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import geometry
from ..config.params import Params


@dataclass
class Border:
    """loop: (L,) cell indices of the outer border, counter-clockwise. detached: (N,) bool.

    method: "band" or "full", the triangulation that found the loop (see `detect_border`).
    """

    loop: np.ndarray
    detached: np.ndarray
    method: str = "full"


BAND_RINGS = 2


def border_band(neighbours: np.ndarray, rings: int = BAND_RINGS) -> tuple[np.ndarray, np.ndarray]:
    """Cells near an edge of the sheet: (band (N,) bool, frontier (N,) bool).

    Edge cells are those with an empty sector (no cell within r_cut in some 60-degree sector);
    the band adds `rings` rings of their sector neighbours; the frontier is the last ring added.
    """
    band = (neighbours < 0).any(axis=1)
    frontier = band
    for _ in range(rings):
        near = neighbours[band]
        grown = band.copy()
        grown[near[near >= 0]] = True
        frontier = grown & ~band
        band = grown
    return band, frontier


def band_applies(p: Params) -> bool:
    """The band triangulation needs sector neighbours and border_edge_max <= r_cut (directed or
    symmetric: the band is found from the directed sector array either way)."""
    return (p.border_method == "band" and p.neighbours == "sectors"
            and p.border_edge_max <= p.r_cut)


def detect_border(x: np.ndarray, p: Params, neighbours: np.ndarray | None = None) -> Border:
    """Alpha-shape border of the largest connected piece; cells outside that piece are detached.

    x: (N, 2) um. With border_method "band" and the current directed sector array `neighbours`
    (N, 6) (`model.neighbours.neighbour_search`'s sectors, before any symmetrising), only the
    band of cells near an edge (`border_band`) is triangulated and the pieces come from the
    sector graph (`geometry.neighbour_components`); a band whose outer loop reaches its frontier
    (too thin to hold the true border) falls back to the full triangulation, as does any setting
    where the band does not apply (`band_applies`). Both give the same loop (tests/model/test_border.py).
    """
    n = len(x)
    if n == 0:
        return Border(np.empty(0, dtype=np.intp), np.zeros(0, dtype=bool))
    if neighbours is not None and band_applies(p):
        edge_max = p.border_edge_max if p.border_edge_max < p.r_cut else None
        labels = geometry.neighbour_components(neighbours, x, edge_max)
        band, frontier = border_band(neighbours, BAND_RINGS)
        idx = np.flatnonzero(band)
        loops, _ = geometry.alpha_shape_loops(x[idx], p.border_edge_max, labels[idx])
        main = _main_label(labels)
        loop = _main_loop([idx[lp] for lp in loops], labels, main)
        if len(loop) and not frontier[loop].any():
            return Border(loop, labels != main, "band")
    loops, labels = geometry.alpha_shape_loops(x, p.border_edge_max)
    main = _main_label(labels)
    return Border(_main_loop(loops, labels, main), labels != main, "full")


def _main_label(labels: np.ndarray) -> int:
    """The label of the largest piece."""
    return int(np.argmax(np.bincount(labels)))


def _main_loop(loops: list, labels: np.ndarray, main: int) -> np.ndarray:
    """The first loop (loops are sorted by area) lying on piece `main`, started at its smallest
    cell index (so the loop does not depend on how the triangulation numbered edges)."""
    for lp in loops:
        if labels[lp[0]] == main:
            return np.roll(lp, -int(np.argmin(lp)))
    return np.empty(0, dtype=np.intp)


@dataclass
class BorderGeometry:
    """Per loop position: H (L,) 1/um, d2H/ds2 (L,) 1/um^3, outward normals (L, 2)."""

    H: np.ndarray
    d2H: np.ndarray
    normals: np.ndarray


def border_geometry(x: np.ndarray, loop: np.ndarray, p: Params) -> BorderGeometry:
    """Curvature (convex negative) and normals of the loop at the current positions."""
    if len(loop) < 3:
        z = np.zeros(len(loop))
        return BorderGeometry(z, z, np.zeros((len(loop), 2)))
    lxy = x[loop]
    if p.curvature_method == "tangent":
        H = geometry.tangent_curvature(lxy)
    else:
        H = geometry.circle_curvature(lxy, min(p.curvature_stencil, (len(loop) - 1) // 2))
    H = geometry.smooth_circular(H, p.curvature_smoothing)
    d2H = geometry.second_derivative_along(H, lxy) if p.bending else np.zeros_like(H)
    return BorderGeometry(H, d2H, geometry.outward_normals(lxy))


def leaders(H: np.ndarray, p: Params) -> np.ndarray:
    """(L,) bool: border cells with H < -Hmax (the paper's leader cells)."""
    return H < -p.Hmax
