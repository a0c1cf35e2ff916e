"""The robustness study: the claims' experiments on many held-out seeds (config `robustness:`).

The claims table is decided on six seeds. The study reruns the experiments the claims read on
`seeds` more (not part of the default run: `snakemake --cores 2 robustness`), judges every claim
on all of them, and counts how often a set of `set_size` of them (the paper's six) gives each
verdict (``leadercells.studies.robustness.analysis`` does the counting on tables).

Its runs are ordinary experiments named ``robustness/<experiment>``, one per experiment of
``CLAIM_EXPERIMENTS`` that the config has, each DERIVED from that `experiments:` block
(``robustness_blocks``): the same substrate(s), `set:`, hours, record and
`common_random_numbers`, so a setting given to a default experiment (a `dt` in its `set:`)
carries over; only the seeds (`seeds` of them from `first_seed`, by default the first seed of
`seed_ranges.verdict.robustness`, ``leadercells.planning.seeds``) and the grid differ: of each grid key,
`grid_levels` levels evenly spaced by index, the ends included (``grid_subset``; 3: the ends and
the middle). The workflow's simulate, summary and events rules make their files.

`overlays:` ({calibrated: config/calibrated.yaml}) names config overlays (files a user would
pass with `--configfile`: per-substrate values under `substrates:`, and `experiments:` blocks'
`set:`) to judge on the same held-out seeds: each is a study of its own, ``robustness_<name>``,
whose experiments ``robustness_<name>/<experiment>`` are the same copies with the overlay's
values: its substrate values where Table 2's stand (below the block's `set:` and grid,
`substrate_set`), its experiments' `set:` merged over the block's. Its outputs go to
results/robustness_<name>/ and results/reproduction/robustness_<name>.csv; Table 2's stay.

This module only reads the config (like ``leadercells.studies.variants``), and names the checkout's commit
(``checkout_commit``) that a robustness table is stamped with.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from pathlib import Path

from ...config.checks import check_keys
from ...config.params import ConfigError
from ...planning.schema import check_block
from ...planning.seeds import study_seeds

__all__ = ["CLAIM_EXPERIMENTS", "DEFAULTS", "checkout_commit", "grid_subset",
           "load_overlay", "robustness_blocks", "robustness_experiment", "robustness_experiments",
           "robustness_settings", "robustness_studies", "study_notes", "validate_robustness"]

#: the claims' roles (``claims.verdicts.ClaimInputs``) -> the experiments they read
CLAIM_EXPERIMENTS = {"substrates": "substrates", "fmax": "fmax_sweep", "fcable": "fcable_sweep"}
#: the defaults of the optional keys
DEFAULTS = {"set_size": 6, "resampled_sets": 200, "sets_seed": 0, "grid_levels": 3, "processes": 2}
PREFIX = "robustness"


def robustness_experiment(experiment: str, study: str = PREFIX) -> str:
    """A robustness study's copy of a default experiment: `<study>/<experiment>`
    (`robustness/<experiment>` for Table 2's study)."""
    return f"{study}/{experiment}"


def robustness_studies(config: Mapping) -> list[str]:
    """The studies: `robustness` (the config's own values) and `robustness_<name>` per overlay
    ([] without a `robustness:` block)."""
    study = robustness_settings(config)
    if not study:
        return []
    return [PREFIX] + [f"{PREFIX}_{name}" for name in (study.get("overlays") or {})]


def load_overlay(config: Mapping, name: str) -> dict:
    """The overlay file of `robustness.overlays.<name>` (``config.overlays.read_overlay``),
    checked: only `substrates:` (known substrates, model values that resolve) and `experiments:`
    (only `set:`); ConfigError naming the key and the file."""
    from ...config.overlays import read_overlay
    from ...config.params import resolve_params

    path = (robustness_settings(config).get("overlays") or {})[name]
    where = f"robustness.overlays.{name}"
    data = read_overlay(path, where, allowed=("substrates", "experiments"))
    for sub, values in data["substrates"].items():
        if sub not in (config.get("substrates") or {}):
            raise ConfigError(f"{where} ({path}): substrates.{sub}: not a substrate of the config")
        try:
            resolve_params(config, sub, values)
        except ConfigError as err:
            raise ConfigError(f"{where} ({path}): substrates.{sub}: {err}") from None
    for exp, block in data["experiments"].items():
        # an experiment the config does not have is no error: the study has nothing of it to run
        check_keys(block, f"{where} ({path}): experiments.{exp}", ("set",))
    return {"substrates": data["substrates"], "experiments": data["experiments"]}


def robustness_settings(config: Mapping) -> dict:
    """The `robustness:` block with the defaults filled in ({} without the block)."""
    block = config.get("robustness")
    if not isinstance(block, Mapping):
        return {}
    return {**DEFAULTS, **dict(block)}


def grid_subset(levels: list, k: int) -> list:
    """`k` of the grid's levels, evenly spaced by index, the first and the last included: index
    floor(i (n - 1) / (k - 1)) for i = 0 .. k - 1 (all of them if k >= n). With k = 3 the ends and
    the middle: of 10 levels the 1st, 5th and 10th, of 9 the 1st, 5th and 9th."""
    n = len(levels)
    if k >= n:
        return list(levels)
    picks = sorted({(i * (n - 1)) // (k - 1) for i in range(k)})
    return [levels[i] for i in picks]


def robustness_blocks(config: Mapping) -> dict:
    """The study's experiment blocks, `robustness/<experiment>` -> block, one per experiment of
    ``CLAIM_EXPERIMENTS`` in the config's `experiments:` ({} without a `robustness:` block).

    Each is a copy of the default block (substrate, set, hours, record, common_random_numbers and
    any key added there later) with `seeds` and `first_seed` from the study and each grid key cut
    to ``grid_subset(levels, grid_levels)``."""
    study = robustness_settings(config)
    if not study:
        return {}
    seeds = study_seeds(config, "robustness")
    out = {}
    for name in robustness_studies(config):
        overlay = load_overlay(config, name[len(PREFIX) + 1:]) if name != PREFIX else None
        for exp in CLAIM_EXPERIMENTS.values():
            base = (config.get("experiments") or {}).get(exp)
            if not isinstance(base, Mapping):
                continue
            block = copy.deepcopy(dict(base))
            block["seeds"], block["first_seed"] = len(seeds), seeds.start
            if block.get("grid"):
                block["grid"] = {k: grid_subset(list(v), int(study["grid_levels"]))
                                 for k, v in block["grid"].items()}
            if overlay is not None:
                block["set"] = {**dict(block.get("set") or {}),
                                **dict((overlay["experiments"].get(exp) or {}).get("set") or {})}
                block["substrate_set"] = overlay["substrates"]
            out[robustness_experiment(exp, name)] = block
    return out


#: the claims that read a sweep: role -> claim
SWEEP_CLAIMS = {"fmax": 5, "fcable": 6}


def study_notes(config: Mapping) -> dict[int, str]:
    """claim -> what the study judges it on that the default claims table does not: the sweep
    levels kept (claims 5, 6) and Table 1 per set of seeds (claim 11)."""
    blocks = robustness_blocks(config)
    notes = {}
    for role, claim in SWEEP_CLAIMS.items():
        exp = CLAIM_EXPERIMENTS[role]
        name = robustness_experiment(exp)
        if name not in blocks:
            continue
        base = (config["experiments"][exp].get("grid") or {})
        for key, levels in (blocks[name].get("grid") or {}).items():
            shown = ", ".join(f"{v:g}" if isinstance(v, (int, float)) else str(v) for v in levels)
            notes[claim] = (f"{key} at {shown} ({len(levels)} of the {len(base.get(key, levels))} "
                            f"levels of experiments.{exp})")
    if robustness_experiment(CLAIM_EXPERIMENTS["substrates"]) in blocks:
        notes[11] = "Table 1 of each set's runs (the default claims table: of all its runs)"
    return notes


def robustness_experiments(config: Mapping) -> list[str]:
    """The names of the study's experiments, in ``CLAIM_EXPERIMENTS`` order ([] without the block)."""
    return list(robustness_blocks(config))


def validate_robustness(config: Mapping) -> None:
    """Check the `robustness:` block; ConfigError naming the key. (Its seeds against
    `seed_ranges.verdict.robustness`: ``leadercells.planning.seeds.validate_seed_ranges``.) A config with
    none of the claims' experiments is no error: the study then has nothing to run, and the
    workflow plans no robustness target."""
    study = config.get("robustness")
    if study is None:
        return
    check_block(study, "robustness")       # keys, types and minima: the schema
    s = robustness_settings(config)
    for name in s.get("overlays") or {}:
        load_overlay(config, name)
    if s["set_size"] > s["seeds"]:
        raise ConfigError(f"robustness.set_size: {s['set_size']} seeds per set, but the study has "
                          f"only {s['seeds']} (robustness.seeds)")


def checkout_commit(path: str | Path = ".") -> str:
    """The commit of the git checkout at ``path`` (short hash), with ``+dirty`` when a tracked file
    differs from it; 'unknown' outside a checkout or without git (`planning.ledger.checkout_state`)."""
    # the ledger reads pandas and the run files' io: imported here, so that the planner (and
    # `import leadercells`) stays light
    from ...planning.ledger import checkout_state

    commit, tree = checkout_state(path)
    return commit + ("+dirty" if tree == "dirty" else "")
