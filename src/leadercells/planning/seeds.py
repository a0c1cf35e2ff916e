"""Seed ranges: the seeds the claims are judged on, held out from every search.

A verdict (the claims table, a robustness study) must be made on runs that no search used to
choose anything. The config's `seed_ranges:` block declares, as inclusive ranges of run seeds,

    seed_ranges:
      verdict:                                  # seeds verdicts are made on; no search draws here
        experiments: {first: 0, last: 999}      # the experiments: blocks (the claims table)
        robustness: {first: 1000, last: 9999}   # the robustness study (config robustness:)
      search: {first: 10000, last: 19999}       # the variant study, the sensitivity screen, the calibration

and `validate_seed_ranges` checks, before any job: the search range overlaps no verdict range;
every experiments block's seeds lie in `verdict.experiments`; every search study's seeds
(`variants:`, `sensitivity:`, `calibration:`, the time-step check `numerics.timestep:`: `seeds`
runs from `first_seed`, by default the search range's first seed) lie in `search`; every verdict
study's seeds (`robustness:`, `VERDICT_STUDIES`: `seeds` from `first_seed`, by default the first
seed of its own verdict range) lie in that verdict range. `check_held_out` repeats the check on
the seeds of the tables a verdict is made from. Without a `seed_ranges:` block the ranges above
apply (`DEFAULT_RANGES`).

An experiments block runs seeds 0 .. seeds-1 (`block_seeds`; a block carrying `first_seed`, as
the variant study's blocks do, starts there). This module reads only the config.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from ..config.params import ConfigError
from .schema import check_blocks

__all__ = ["DEFAULT_RANGES", "SEARCH_STUDIES", "VERDICT_STUDIES", "block_seeds", "check_held_out",
           "search_range", "study_seeds", "validate_seed_ranges", "verdict_ranges"]

DEFAULT_RANGES = {
    "verdict": {"experiments": {"first": 0, "last": 999}, "robustness": {"first": 1000, "last": 9999}},
    "search": {"first": 10000, "last": 19999},
}
#: The config blocks of the studies that choose (parameters, model choices) and so draw their
#: seeds from the search range.
SEARCH_STUDIES = ("variants", "sensitivity", "calibration", "numerics.timestep")
#: The config blocks of the studies that judge (the claims on many seeds): block -> the verdict
#: range of `seed_ranges.verdict` their seeds come from.
VERDICT_STUDIES = {"robustness": "robustness"}


def _block(config: Mapping, path: str):
    """The config block at a dotted path (e.g. 'numerics.timestep'), or None."""
    out = config
    for key in path.split("."):
        out = out.get(key) if isinstance(out, Mapping) else None
    return out


def _range(value: Mapping, where: str) -> tuple[int, int]:
    """(first, last) of a range the schema has checked ({first, last}, integers >= 0)."""
    first, last = value["first"], value["last"]
    if last < first:
        raise ConfigError(f"{where}: last ({last}) is below first ({first})")
    return first, last


def _ranges(config: Mapping) -> Mapping:
    block = config.get("seed_ranges")
    return DEFAULT_RANGES if block is None else block


def verdict_ranges(config: Mapping) -> dict[str, tuple[int, int]]:
    """name -> (first, last) of every verdict range."""
    verdict = _ranges(config)["verdict"]
    return {str(k): _range(v, f"seed_ranges.verdict.{k}") for k, v in verdict.items()}


def search_range(config: Mapping) -> tuple[int, int]:
    """(first, last) of the search range."""
    return _range(_ranges(config).get("search"), "seed_ranges.search")


def block_seeds(block: Mapping) -> range:
    """The seeds of an experiment block: `seeds` of them from `first_seed` (default 0)."""
    first = int(block.get("first_seed", 0))
    return range(first, first + int(block["seeds"]))


def _study_range(config: Mapping, study: str) -> tuple[tuple[int, int], str]:
    """The range a study draws from and its config key: a verdict range for `VERDICT_STUDIES`,
    else the search range."""
    if study in VERDICT_STUDIES:
        name = VERDICT_STUDIES[study]
        ranges = verdict_ranges(config)
        if name not in ranges:
            raise ConfigError(f"seed_ranges.verdict.{name}: missing (the range the {study}: "
                              "study draws its seeds from)")
        return ranges[name], f"seed_ranges.verdict.{name}"
    return search_range(config), "seed_ranges.search"


def study_seeds(config: Mapping, study: str) -> range:
    """The seeds of a study: `seeds` of them from the study's `first_seed`, by default the first
    seed of its range (the search range for `SEARCH_STUDIES`, the study's verdict range for
    `VERDICT_STUDIES`)."""
    block = _block(config, study) or {}
    first = block.get("first_seed", _study_range(config, study)[0][0])
    return range(int(first), int(first) + int(block.get("seeds", 0)))


def _overlap(a: tuple[int, int], b: tuple[int, int]) -> bool:
    return a[0] <= b[1] and b[0] <= a[1]


def validate_seed_ranges(config: Mapping) -> None:
    """Check the ranges and every study's seeds against them; ConfigError naming the key. The
    blocks read (the ranges, the studies' seeds and first_seed) first against the schema."""
    check_blocks(config, "seed_ranges",
                 *sorted({s.split(".")[0] for s in SEARCH_STUDIES + tuple(VERDICT_STUDIES)}))
    verdicts = verdict_ranges(config)
    search = search_range(config)
    for name, rng in verdicts.items():
        if _overlap(rng, search):
            raise ConfigError(f"seed_ranges.search: seeds {search[0]}-{search[1]} overlap the "
                              f"verdict range seed_ranges.verdict.{name} ({rng[0]}-{rng[1]}); a "
                              "search may not draw from the seeds a verdict is made on")
    lo, hi = verdicts["experiments"]
    for name, exp in (config.get("experiments") or {}).items():
        if not isinstance(exp, Mapping) or not isinstance(exp.get("seeds"), int):
            continue                                   # validate_experiments names the key
        seeds = block_seeds(exp)
        if seeds and (seeds[0] < lo or seeds[-1] > hi):
            raise ConfigError(f"experiments.{name}.seeds: seeds {seeds[0]}-{seeds[-1]} leave the "
                              f"verdict range seed_ranges.verdict.experiments ({lo}-{hi})")
    for study in SEARCH_STUDIES + tuple(VERDICT_STUDIES):
        sb = _block(config, study)
        if not isinstance(sb, Mapping) or "seeds" not in sb:
            continue
        (lo, hi), key_range = _study_range(config, study)
        first, n = sb.get("first_seed", lo), sb["seeds"]
        last = first + n - 1
        if first < lo or last > hi:
            key = "first_seed" if "first_seed" in sb else "seeds"
            why = ("a search draws only from seeds no verdict uses" if study in SEARCH_STUDIES
                   else "a verdict study draws only from its own held-out range")
            what = "the search range" if study in SEARCH_STUDIES else "its verdict range"
            raise ConfigError(f"{study}.{key}: seeds {first}-{last} leave {what} "
                              f"{key_range} ({lo}-{hi}); {why}")


def check_held_out(config: Mapping, seeds: Iterable, where: str) -> None:
    """Refuse a verdict made on a seed of the search range or outside every verdict range.

    seeds: the seeds of the runs the verdict reads (e.g. the `seed` column of the summaries);
    where: what is being judged, for the message.
    """
    search = search_range(config)
    verdicts = verdict_ranges(config)
    used = sorted({int(s) for s in seeds})
    bad = [s for s in used if search[0] <= s <= search[1]]
    if bad:
        raise ConfigError(f"{where}: seeds {bad[:5]} lie in the search range seed_ranges.search "
                          f"({search[0]}-{search[1]}); a verdict must be made on held-out seeds")
    outside = [s for s in used if not any(lo <= s <= hi for lo, hi in verdicts.values())]
    if outside:
        raise ConfigError(f"{where}: seeds {outside[:5]} lie in no verdict range of "
                          f"seed_ranges.verdict ({', '.join(verdicts)})")
