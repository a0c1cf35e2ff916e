"""Leader onsets and divisions of a run, their controls, and the fields around them in the event's
frame (docs/events.md). One concern per module:

* ``config``: the ``analysis.events`` block, typed and checked (``event_config``), its axes;
* ``runfile``: the plain (time, cell) arrays of a run file (``RunArrays``, ``run_arrays``);
* ``detect``: onsets, origins, tortuosity, divisions and lineages on plain arrays;
* ``controls``: random and matched controls of each event, on their own random streams;
* ``frame``: the event frame and the maps sampled in it;
* ``quantities``: the numbers each sample gives (disc means of its maps, the followers' density
  behind, the grid-free divergence), known-answer tested;
* ``analyse``: one run (``analyse_run``);
* ``aggregate``: all runs: the samples, per-run and per-substrate tables (``event_table``, the
  function the claims also call on any subset of runs), the order by region and the maps
  (``combine``);
* ``files``: the same over run files (``analyse_files``).

Frames must be evenly spaced (``record: full``). Lags are whole frames: lag L min of an event at
frame k is frame k + round(L / spacing). Units: um, h; lags in minutes.
"""

from ...stats import bootstrap_difference, run_weights
from .aggregate import (
    EVENT_TABLE_COLUMNS,
    PER_RUN_COLUMNS,
    SAMPLES_CSV_COLUMNS,
    combine,
    event_table,
    per_run_table,
    regions_table,
    representative,
    samples_table,
)
from .analyse import (
    EVENTS,
    GROUPS,
    MAP_FIELDS,
    QUANTITY_COLUMNS,
    REGION_COLUMNS,
    SELECT_FIELD,
    analyse_run,
    lag_frames,
)
from .config import EVENT_KEYS, event_config, lag_axis, map_axis
from .controls import CONTROL_GROUPS, COVARIATES, control_rng, controls, nearest, sheet_centre
from .detect import (
    DIVISION_COLUMNS,
    ONSET_COLUMNS,
    children,
    divisions,
    find_events,
    leader_onsets,
    lineage_cell,
    origins,
    tortuosity,
    tracked,
)
from .files import analyse_files
from .frame import SAMPLED, event_frame, frame_data, outward_directions, sample_bins, sample_maps
from .quantities import (
    CELL_QUANTITIES,
    DERIVED,
    MAP_QUANTITIES,
    follower_density_behind,
    local_divergence,
    map_quantities,
    quantities,
    region_order,
)
from .runfile import RunArrays, even_spacing, run_arrays

__all__ = [
    "CELL_QUANTITIES", "CONTROL_GROUPS", "COVARIATES", "DERIVED", "DIVISION_COLUMNS",
    "EVENTS", "EVENT_KEYS", "EVENT_TABLE_COLUMNS", "GROUPS", "MAP_FIELDS", "MAP_QUANTITIES",
    "ONSET_COLUMNS", "PER_RUN_COLUMNS", "QUANTITY_COLUMNS", "REGION_COLUMNS", "SAMPLED",
    "SAMPLES_CSV_COLUMNS", "SELECT_FIELD", "RunArrays", "analyse_files", "analyse_run",
    "bootstrap_difference", "children", "combine", "control_rng", "controls", "divisions",
    "even_spacing", "event_config", "event_frame", "event_table", "find_events",
    "follower_density_behind", "frame_data", "lag_axis", "lag_frames", "leader_onsets",
    "lineage_cell", "local_divergence", "map_axis", "map_quantities", "nearest", "origins",
    "outward_directions", "per_run_table", "quantities", "region_order", "regions_table",
    "representative", "run_arrays", "run_weights", "sample_bins", "sample_maps",
    "samples_table", "sheet_centre", "tortuosity", "tracked",
]
