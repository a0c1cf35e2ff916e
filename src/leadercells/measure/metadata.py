"""What each summary column is, stated once beside its name (``measure.columns``): its figure
title and axis label, its unit, the format of its value in the documents' tables, the runs it has
a value in, and its short head (heat maps and wide tables). The figures (``figures.style``,
``figures.sensitivity``, ``figures.variants``) and the documents' tables (``reporting.tables``)
read them here: ``METADATA[name]``, ``label(name, place)``, ``value_format(name, place)``.

The places word some observables their own way (the summary table's "leaders (% of border)", the
held-out table's "leaders (%)", the variant table's "psi6" against the heat maps' "|<psi6>|"):
``words`` holds a place's own text where it is not the short head, ``formats`` a place's own
format where it is not the observable's. The summary's identifying columns (the run's name,
substrate, seed, grid keys, time step) are no observables: ``NO_METADATA`` says why for each."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

__all__ = ["EVERY_RUN", "GRID_KEY", "HELDOUT", "METADATA", "NO_METADATA", "PLACES", "SENSITIVITY", "SUMMARY",
           "VARIANT_MAP", "VARIANTS", "WITH_FINGERS", "WITH_LEADERS", "WITH_PROTRUSIONS",
           "Observable", "label", "value_format"]

#: The places that label observables beside the figures' titles and axes.
SUMMARY = "summary table"          # reporting.tables.summary_markdown
HELDOUT = "held-out table"         # reporting.tables.HELDOUT_MEANS
VARIANTS = "variant table"         # reporting.tables.variants_markdown
VARIANT_MAP = "variant map"        # figures.variants.heatmap
SENSITIVITY = "sensitivity map"    # figures.sensitivity.heatmap
PLACES = (SUMMARY, HELDOUT, VARIANTS, VARIANT_MAP, SENSITIVITY)

#: The runs an observable has a value in (elsewhere NaN).
EVERY_RUN = "every run"
WITH_LEADERS = "runs with leaders"
WITH_PROTRUSIONS = "runs with a protrusion beyond the local front"
WITH_FINGERS = "runs with a finger"


@dataclass(frozen=True)
class Observable:
    """One summary column: name, figure title, axis label (with the unit), unit, format spec of
    its value in the tables, the runs it has a value in, short head (default: the name), and the
    places' own words and formats (``PLACES``)."""
    name: str
    title: str
    axis: str
    unit: str
    fmt: str
    runs: str = EVERY_RUN
    short: str = ""
    words: Mapping[str, str] = field(default_factory=dict)
    formats: Mapping[str, str] = field(default_factory=dict)

    def __post_init__(self):
        if not self.short:
            object.__setattr__(self, "short", self.name)
        for where in (*self.words, *self.formats):
            if where not in PLACES:
                raise ValueError(f"{self.name}: unknown place {where!r} (one of {PLACES})")


_O = Observable
_ENTRIES = (
    # the section-9 measurements (columns.MEASUREMENTS)
    _O("leader_pct_border", "Leader cells at 16 h", "leaders (% of border cells)",
       "% of border cells", ".1f", short="leaders %",
       words={SUMMARY: "leaders (% of border)", HELDOUT: "leaders (%)"}),
    _O("leader_pct_all", "Leader cells at 16 h", "leaders (% of all cells)", "% of all cells",
       ".1f", short="leaders % all"),
    _O("normalised_area", "Normalised monolayer area", "area A(16 h) / A(0 h) (ratio, 1)", "1",
       ".2f", short="area", words={SUMMARY: "area A(16 h)/A(0)", SENSITIVITY: "area ratio"}),
    _O("radial_velocity", "Radial velocity, 50-100 µm band", "radial velocity (µm/h)", "µm/h",
       ".2f", short="radial v",
       words={SUMMARY: "radial v, 50-100 um band (um/h)", HELDOUT: "radial v (um/h)"}),
    _O("piv_velocity", "PIV velocity, 50-100 µm band", "PIV speed (µm/h)", "µm/h", ".2f",
       short="PIV v", words={SUMMARY: "PIV speed (um/h)", HELDOUT: "PIV (um/h)"}),
    _O("n_cells", "Cell count", "cells (count)", "count", ".0f", short="cells"),
    _O("n_detached", "Detached cells", "detached cells (count)", "count", ".0f"),
    _O("detached_pct", "Detached cells", "detached (% of all cells)", "% of all cells", ".1f",
       short="detached %"),
    # measure_run's bookkeeping (columns.BOOKKEEPING)
    _O("time_h", "Frame measured", "frame time (h)", "h", ".3g"),
    _O("n_border", "Border cells", "border cells (count)", "count", ".0f"),
    _O("n_leaders", "Leader cells", "leader cells (count)", "count", ".0f"),
    _O("area_um2", "Monolayer area", "area (µm²)", "µm²", ".0f"),
    _O("area0_um2", "Monolayer area at 0 h", "area at 0 h (µm²)", "µm²", ".0f"),
    _O("n_band", "Cells in the 50-100 µm band", "cells in the band (count)", "count", ".0f"),
    _O("n_piv_bins", "PIV bins in the 50-100 µm band", "PIV bins in the band (count)", "count",
       ".0f"),
    _O("piv_dt_h", "PIV time step", "PIV time step (h)", "h", ".3g"),
    # the morphology (columns.MORPHOLOGY, docs/morphology.md)
    # the old count: interior cells beyond 20 µm of the local front, i.e. spikes, not fingers
    # (the column keeps its name; fingers are finger_count, below)
    _O("n_fingers", "Protrusions beyond 20 µm (spikes)",
       "protrusions beyond 20 µm per sheet (count)", "count", ".1f", short="spikes >20 um",
       words={SUMMARY: "protrusions >20 um (spikes) per sheet"}),
    _O("finger_mean_depth", "Finger depth", "depth beyond the local front (µm)", "µm", ".1f",
       runs=WITH_PROTRUSIONS),
    _O("leader_finger_pct", "Leaders on fingers", "leaders on a finger (% of leaders)",
       "% of leaders", ".1f", runs=WITH_LEADERS),
    _O("facet", "Facets (6-fold outline)", "2 |c6| / c0 of r(θ) (1)", "1", ".3f", short="facet"),
    _O("psi6", "Lattice order", "|<ψ6>| over all cells (1)", "1", ".3f", short="|<psi6>|",
       words={SUMMARY: "abs(psi6)", HELDOUT: "abs(psi6)", VARIANTS: "psi6"},
       formats={VARIANTS: ".2f", VARIANT_MAP: ".2f"}),
    _O("off_sheet_pct", "Off the sheet at contact", "cells off the sheet (% of all cells)",
       "% of all cells", ".1f", short="off sheet %",
       words={SUMMARY: "off sheet at 35 um (%)", HELDOUT: "off sheet (%)"}),
    _O("border_spacing", "Border spacing", "median distance of border neighbours (µm)", "µm",
       ".1f", short="border spacing"),
    # the finger measure (columns.FINGER_COLUMNS, docs/morphology.md)
    _O("finger_count", "Fingers (L, W >= 2 d, N >= 5)", "fingers per sheet (count)", "count",
       ".1f"),
    _O("spike_count", "Spikes", "spikes per sheet (count)", "count", ".1f"),
    _O("lobe_count", "Lobes", "lobes per sheet (count)", "count", ".1f"),
    _O("fingers_per_mm", "Fingers per mm of front", "fingers per mm of front (1/mm)", "1/mm",
       ".2f"),
    _O("finger_length", "Finger length", "mean finger length L (µm)", "µm", ".1f",
       runs=WITH_FINGERS),
    _O("finger_width", "Finger width", "mean finger width W (µm)", "µm", ".1f",
       runs=WITH_FINGERS),
    _O("finger_cells", "Cells per finger", "mean cells per finger N (cells)", "cells", ".1f",
       runs=WITH_FINGERS),
    _O("finger_tip_speed_ratio", "Finger tip speed", "tip speed / mean front speed (1)", "1",
       ".2f", runs=WITH_FINGERS),
    _O("finger_leader_tip_pct", "Leaders at finger tips", "fingers with a leader at the tip (%)",
       "%", ".1f", runs=WITH_FINGERS),
    _O("front_roughness", "Front roughness", "sd of r(θ) (µm)", "µm", ".1f"),
    _O("front_mode", "Front's dominant mode", "Fourier mode k of r(θ) (1)", "1", ".0f"),
    _O("front_mode_amp", "Front's dominant mode amplitude", "2 |c_k| / c_0 of r(θ) (1)", "1",
       ".3f"),
    _O("velocity_corr_length", "Velocity correlation length",
       "velocity correlation length (µm)", "µm", ".1f"),
    _O("hole_pct", "Holes in the sheet", "holes' area (% of the area inside the border)",
       "% of the area inside the border", ".1f"),
)
del _O

#: name -> Observable, every summary column that is an observable (grouped as measure.columns
#: groups them: the measurements, the bookkeeping, the morphology, the finger measure).
METADATA: Mapping[str, Observable] = MappingProxyType({o.name: o for o in _ENTRIES})

#: The summary columns that are no observables, and why.
NO_METADATA: Mapping[str, str] = MappingProxyType({
    "experiment": "the run's experiment (its name): an identifier",
    "substrate": "the run's substrate (its name): an identifier",
    "seed": "the run's seed: an identifier",
    "run": "the run's name: an identifier",
    "level": "the run's level label (an experiment grouped by level): an identifier",
    "dt_min": "the time step the run ran at (min): a parameter, not a measurement",
})
#: Why a grid key (a parameter an experiment varies: Fmax, Fcable, ...) has no metadata.
GRID_KEY = "a grid key: the level of a parameter the experiment varies, not a measurement"


def label(name: str, place: str) -> str:
    """The head of observable `name` at `place` (one of ``PLACES``): the place's own words, else
    the short head; the name itself for a column without metadata."""
    if place not in PLACES:
        raise ValueError(f"unknown place {place!r} (one of {PLACES})")
    o = METADATA.get(name)
    return name if o is None else o.words.get(place, o.short)


def value_format(name: str, place: str) -> str:
    """The format spec of observable `name`'s value at `place`: the place's own, else the
    observable's."""
    if place not in PLACES:
        raise ValueError(f"unknown place {place!r} (one of {PLACES})")
    o = METADATA[name]
    return o.formats.get(place, o.fmt)
