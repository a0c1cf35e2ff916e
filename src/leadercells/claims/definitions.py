"""What each claim part of claims 1-6 tests, and the monolayer's sanity limits: written once,
read by the verdicts (``claims.verdicts``), the calibration's margins (``claims.margins``,
config ``calibration.loss.claims``) and the variant study (``claims.variant_scores``).

A ``ClaimPart`` names the experiment whose summary.csv it reads (``substrates``: the three
substrates; ``fmax``: the Fmax sweep; ``fcable``: the Fcable sweep; the roles of
``ClaimInputs`` and the scenes of the calibration), the observable (a summary.csv column) and
its kind with the groups it compares:

* ``highest``: ``top`` has the highest mean among the substrates;
* ``similar``: the two substrates of ``pair`` do not differ;
* ``order``: the means fall in the order of ``order`` (first highest);
* ``flat``: no change over the levels of the sweep key ``x``;
* ``slope``: the observable rises with the sweep key ``x``.

``SANITY_LIMITS`` is the table of the sanity checks: for each limit its config key and default,
the summary.csv column whose per-substrate means it bounds, the bound, the calibration's
constraint name and the variant study's pass/fail column.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["KINDS", "PARTS", "SANITY_CHECKS", "SANITY_DEFAULTS", "SANITY_LIMITS", "ClaimPart",
           "SanityLimit", "claim_part", "parts_of"]

KINDS = ("highest", "order", "similar", "flat", "slope")
#: the experiments a part can read, as ClaimInputs and the calibration's scenes name them
EXPERIMENTS = {"substrates": "the substrates experiment", "fmax": "the Fmax sweep",
               "fcable": "the Fcable sweep"}


@dataclass(frozen=True)
class ClaimPart:
    """One tested part of a claim.

    name: its name in the calibration (config ``calibration.loss.claims``, trials.csv's
    margin_<name>); claim: the paper's claim number; part: its name in evidence.csv;
    experiment: ``substrates``, ``fmax`` or ``fcable``; observable: the summary.csv column;
    kind: one of ``KINDS``; top / pair / order: the substrates compared; x: the sweep key.
    """
    name: str
    claim: int
    part: str
    experiment: str
    observable: str
    kind: str
    top: str | None = None
    pair: tuple[str, str] | None = None
    order: tuple[str, ...] | None = None
    x: str | None = None

    def __post_init__(self):
        need = {"highest": "top", "similar": "pair", "order": "order", "flat": "x", "slope": "x"}
        if self.kind not in need or getattr(self, need[self.kind]) is None:
            raise ValueError(f"claim part {self.name}: kind {self.kind!r} needs {need.get(self.kind)}")
        if self.experiment not in EXPERIMENTS:
            raise ValueError(f"claim part {self.name}: unknown experiment {self.experiment!r}")

    @property
    def substrates(self) -> tuple[str, ...]:
        """The substrates the part names (none for a sweep)."""
        return ((self.top,) if self.top else ()) + tuple(self.pair or ()) + tuple(self.order or ())


_BY_VELOCITY = ("33kPa", "21kPa", "9.4kPa")

#: name -> part, in claim order
PARTS: dict[str, ClaimPart] = {p.name: p for p in (
    ClaimPart("claim1_top", 1, "top", "substrates", "leader_pct_border", "highest", top="21kPa"),
    ClaimPart("claim1_similar", 1, "similar", "substrates", "leader_pct_border", "similar",
              pair=("9.4kPa", "33kPa")),
    ClaimPart("claim2_top", 2, "top", "substrates", "normalised_area", "highest", top="33kPa"),
    ClaimPart("claim2_similar", 2, "similar", "substrates", "normalised_area", "similar",
              pair=("9.4kPa", "21kPa")),
    ClaimPart("claim3_radial", 3, "radial_velocity", "substrates", "radial_velocity", "order",
              order=_BY_VELOCITY),
    ClaimPart("claim3_piv", 3, "piv_velocity", "substrates", "piv_velocity", "order",
              order=_BY_VELOCITY),
    ClaimPart("claim4_top", 4, "top", "substrates", "n_cells", "highest", top="21kPa"),
    ClaimPart("claim5_area", 5, "expansion", "fmax", "normalised_area", "slope", x="Fmax"),
    ClaimPart("claim5_flat", 5, "not_significant", "fmax", "leader_pct_border", "flat", x="Fmax"),
    ClaimPart("claim6_flat", 6, "no_change", "fcable", "leader_pct_border", "flat", x="Fcable"),
)}


def claim_part(name: str) -> ClaimPart:
    """The part called ``name``; KeyError naming the known parts otherwise."""
    try:
        return PARTS[name]
    except KeyError:
        raise KeyError(f"{name!r} is not a claim part (known: {', '.join(PARTS)})") from None


def parts_of(claim: int) -> list[ClaimPart]:
    """The parts of one claim, in definition order."""
    return [p for p in PARTS.values() if p.claim == claim]


# --------------------------------------------------------------------------------------------
# The sanity limits


@dataclass(frozen=True)
class SanityLimit:
    """One sanity limit on the per-substrate means of a summary.csv column, on every substrate.

    key: its config key (``variants.score``, ``calibration.constraints``) and default; bound:
    ``min`` (mean >= limit), ``max`` (mean <= limit; ``below``: mean < limit for the pass/fail
    check) or ``range`` (low <= mean <= high); constraint: the calibration's constraint name
    (feasible where <= 0); check: the variant study's pass/fail column.
    """
    key: str
    default: float | list
    column: str
    bound: str
    constraint: str
    check: str
    below: bool = False

    def passes(self, mean: float, limit) -> bool:
        """Whether one substrate's mean passes (NaN fails)."""
        if self.bound == "min":
            return mean >= limit
        if self.bound == "max":
            return mean < limit if self.below else mean <= limit
        lo, hi = limit
        return lo <= mean <= hi


SANITY_LIMITS = (
    SanityLimit("min_fingers", 1.0, "n_fingers", "min", "fingers", "sane_fingers"),
    SanityLimit("max_off_sheet_pct", 2.0, "off_sheet_pct", "max", "off_sheet", "sane_cohesion",
                below=True),
    SanityLimit("max_psi6", 0.10, "psi6", "max", "psi6", "sane_lattice"),
    SanityLimit("max_facet", 0.06, "facet", "max", "facet", "sane_lattice"),
    SanityLimit("area_range", [1.3, 3.5], "normalised_area", "range", "area", "sane_area"),
)
#: config key -> default (config variants.score and calibration.constraints override them)
SANITY_DEFAULTS = {s.key: s.default for s in SANITY_LIMITS}
#: the variant study's pass/fail columns, in table order
SANITY_CHECKS = tuple(dict.fromkeys(s.check for s in SANITY_LIMITS))
