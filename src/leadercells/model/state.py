"""The state of a monolayer: one small dataclass of arrays (units um, h)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class State:
    """Cells alive at time `t`.

    x:      (N, 2) float64, positions, um
    v:      (N, 2) float64, velocities, um/h
    eta:    (N, 2) float64, Ornstein-Uhlenbeck noise (Eq 4), h^-1/2
    ids:    (N,) int64, persistent cell ids
    parent: (N,) int64, id of the mother (-1 for seeded cells)
    birth:  (N,) float64, birth time, h
    t:      float, time, h
    next_id: int, the id the next born cell receives
    sector_angle: (N,) float64 or None, radians: where each cell's first neighbour sector starts
            under sector_frame random (drawn at birth); None under the other frames
    """

    x: np.ndarray
    v: np.ndarray
    eta: np.ndarray
    ids: np.ndarray
    parent: np.ndarray
    birth: np.ndarray
    t: float = 0.0
    next_id: int = 0
    sector_angle: np.ndarray | None = None

    @property
    def n(self) -> int:
        return self.x.shape[0]
