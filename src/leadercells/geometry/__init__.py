"""Geometry shared by the simulator and the measurements (base layer), one concern per module.

* `sectors`: candidate pairs, the nearest cell per 60-degree sector, padded neighbour lists;
* `triangulation`: Delaunay edges, the alpha-shape border loops, connected pieces;
* `curves`: curvature, smoothing, normals and derivatives along a loop;
* `polygons`: area, distance to a polyline, point in polygon.

All functions take plain arrays; positions in um. Every public name is re-exported here.
"""

from .curves import (
    circle_curvature,
    outward_normals,
    second_derivative_along,
    smooth_circular,
    tangent_curvature,
)
from .polygons import distance_to_polyline, points_in_polygon, polygon_area
from .sectors import (
    N_SECTORS,
    candidate_pairs,
    frame_vectors,
    padded_lists,
    sector_index,
    sector_neighbours,
    sector_search,
    sorted_padded,
)
from .triangulation import alpha_shape_loops, cycles, delaunay_edges, neighbour_components

__all__ = [
    "N_SECTORS", "alpha_shape_loops", "candidate_pairs", "circle_curvature", "cycles",
    "delaunay_edges", "distance_to_polyline", "frame_vectors", "neighbour_components",
    "outward_normals", "padded_lists", "points_in_polygon", "polygon_area",
    "second_derivative_along", "sector_index", "sector_neighbours", "sector_search", "smooth_circular",
    "sorted_padded", "tangent_curvature",
]
