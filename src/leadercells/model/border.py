"""The monolayer border (MODEL.md section 4): loop, curvature H, normals, detached cells."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import geometry
from ..params import Params


@dataclass
class Border:
    """loop: (L,) cell indices of the outer border, counter-clockwise. detached: (N,) bool."""

    loop: np.ndarray
    detached: np.ndarray


def detect_border(x: np.ndarray, p: Params) -> Border:
    """Alpha-shape border of the largest connected piece; cells outside that piece are detached."""
    n = len(x)
    loops, labels = geometry.alpha_shape_loops(x, p.border_edge_max)
    if n == 0:
        return Border(np.empty(0, dtype=np.intp), np.zeros(0, dtype=bool))
    main = np.argmax(np.bincount(labels))
    detached = labels != main
    loop = np.empty(0, dtype=np.intp)
    for lp in loops:  # sorted by area: the first loop lying on the main piece
        if labels[lp[0]] == main:
            loop = lp
            break
    return Border(loop, detached)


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
