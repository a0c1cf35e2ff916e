"""Measurements on run files (docs/netcdf.md): 16 h observables, morphology, seeding statistics,
sweep statistics.

Never imports the simulator; reads a Dataset that follows the run-file contract, or plain arrays.
"""

from .observables import (
    band_mask,
    border_polygon,
    distance_to_polyline,
    frame,
    frame_index,
    frame_times,
    leader_percentage,
    measure_run,
    normalised_area,
    piv_field,
    piv_velocity,
    points_in_polygon,
    polygon_area,
    radial_velocity,
)
from .morphology import (
    MORPHOLOGY,
    facet_measure,
    fingers,
    global_psi6,
    morphology_of_run,
    off_sheet_fraction,
)
from .seeding_stats import (
    DEFAULT_R_CUT,
    TABLE1_COLUMNS,
    neighbour_angles,
    neighbour_stats,
    run_params,
    runs_by_substrate,
    sector_neighbours,
    seeding_sample,
    substrate_order,
    table1,
)
from .stats import anova_bonferroni, stats_table

__all__ = [
    "MORPHOLOGY", "facet_measure", "fingers", "global_psi6", "morphology_of_run",
    "off_sheet_fraction", "DEFAULT_R_CUT", "TABLE1_COLUMNS", "run_params", "runs_by_substrate",
    "seeding_sample", "substrate_order", "table1", "anova_bonferroni", "band_mask", "border_polygon", "distance_to_polyline", "frame", "frame_index",
    "frame_times", "leader_percentage", "measure_run", "neighbour_angles", "neighbour_stats",
    "normalised_area", "piv_field", "piv_velocity", "points_in_polygon", "polygon_area",
    "radial_velocity", "sector_neighbours", "stats_table",
]
