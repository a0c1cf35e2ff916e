"""The variant study: the model's open choices, each run through the same scenes and scored.

The config's `variants:` block (not part of the default run; `snakemake --cores 2 variants`) names

- `choices`: variant name -> model-parameter overrides (the open choices: neighbour rule, sector
  frame, u1_sign, cable direction, F0, curvature, alpha edge, ...); `{}` is the config's default;
  `parameter_set: <name>` carries a named set of `parameter_sets:` (e.g. `parent`, Table 2's ref
  12 column), which the scene's set and grid override;
- `scenes`: scene name -> an experiment block without seeds/hours/record (`substrate`, optional
  `set:` and `grid:`): the three substrates, and the ends of the Fmax and Fcable sweeps;
- `seeds`, `first_seed`, `hours`, `record`, `set` (model overrides of every run, e.g. dt and
  integrator, on top of the scenes and choices): shared by every scene (the seeds from the search range
  of `seed_ranges:`, `leadercells.planning.seeds`, by default its first seed on); `score:` the sanity limits (below).

Every (choice, scene) pair is an ordinary experiment named `variants/{choice}/{scene}`
(`variant_blocks`): the scene's `set:` merged with the choice's overrides,
fanned out over substrate x grid x seed, simulated and measured by the experiments' own rules into
`results/variants/{choice}/{scene}/runs/*.nc` and `.../summary.csv`. The scores
(`leadercells.claims.variant_scores`, on the claims of `leadercells.claims.verdicts`) go to
`results/variants/scores.csv`.

This module only reads the config (like `leadercells.planning.experiments`).
"""

from __future__ import annotations

from collections.abc import Mapping

from ..claims.definitions import SANITY_DEFAULTS
from ..config.checks import check_keys, describe
from ..config.parameter_sets import parameter_set
from ..config.params import ConfigError
from ..planning.experiments import SAFE_NAME, substrates_of
from ..planning.seeds import study_seeds
from ..planning.validation import validate_experiments

__all__ = ["VARIANT_KEYS", "SCENE_KEYS", "SCORE_KEYS", "variant_names", "scene_names",
           "variant_experiments", "validate_variants"]

VARIANT_KEYS = ("seeds", "first_seed", "hours", "record", "set", "scenes", "choices", "score")
SCENE_KEYS = ("substrate", "set", "grid")
#: Scenes the scores read, by role: the substrates scene and the two sweeps.
REQUIRED_SCENES = ("substrates", "fmax", "fcable")
#: the sanity limits (claims.definitions.SANITY_LIMITS) and the claims' significance level
SCORE_KEYS = tuple(SANITY_DEFAULTS) + ("alpha",)


def variant_experiment(choice: str, scene: str) -> str:
    """The experiment name of one (choice, scene) pair of the variant study: `variants/{choice}/{scene}`."""
    return f"variants/{choice}/{scene}"


def variant_blocks(config: Mapping) -> dict:
    """The variant study's (choice, scene) pairs as experiment blocks (this module).

    Each block is the scene (substrate, set, grid) with the study's seeds (from `first_seed`, by
    default the first seed of the search range, `leadercells.planning.seeds`), hours and record and the
    choice's overrides merged into `set:`. A choice's `parameter_set: <name>`
    (`leadercells.config.parameter_sets`) stands below the scene (the scene's set and grid win over it);
    its other keys, the model knobs, win over the scene's set (leadercells.studies.variants.validate_variants
    refuses a knob that is also a grid key of the scene); the study's own `set:` (e.g. dt,
    integrator) wins over everything.
    """
    study = config.get("variants") or {}
    seeds = study_seeds(config, "variants") if "seeds" in study else range(0)
    out = {}
    for choice, overrides in (study.get("choices") or {}).items():
        knobs = dict(overrides or {})
        pset_name = knobs.pop("parameter_set", None)
        for scene, sc in (study.get("scenes") or {}).items():
            fixed = {**dict(sc.get("set") or {}), **knobs}
            if pset_name is not None:
                subs = substrates_of(sc)
                pset = parameter_set(config, pset_name, subs[0])
                fixed = {**{k: v for k, v in pset.items() if k not in (sc.get("grid") or {})},
                         **fixed}
            fixed = {**fixed, **dict(study.get("set") or {})}   # the study's set: on top (dt, integrator)
            block = {"substrate": sc["substrate"], "seeds": study["seeds"], "hours": study["hours"],
                     "record": study.get("record", "snapshots"), "set": fixed,
                     "first_seed": seeds.start}
            if sc.get("grid"):
                block["grid"] = dict(sc["grid"])
            out[variant_experiment(choice, scene)] = block
    return out


def variant_names(config: Mapping) -> list[str]:
    """The choices of the study, in config order ([] without a `variants:` block)."""
    return list((config.get("variants") or {}).get("choices") or {})


def scene_names(config: Mapping) -> list[str]:
    return list((config.get("variants") or {}).get("scenes") or {})


def variant_experiments(config: Mapping) -> list[str]:
    """Every `variants/{choice}/{scene}` experiment name, choices outer."""
    return [variant_experiment(c, s) for c in variant_names(config) for s in scene_names(config)]


def validate_variants(config: Mapping) -> None:
    """Check the `variants:` block; raise ConfigError naming the offending key.

    Structure first, then every (choice, scene) block through the experiments' own validation
    (parameter names and types, substrates, seeds, hours), its message re-labelled to the
    variants key.
    """
    study = config.get("variants")
    if study is None:
        return
    check_keys(study, "variants", VARIANT_KEYS, ("seeds", "hours", "scenes", "choices"),
               expected=f"a mapping of {', '.join(VARIANT_KEYS)}")
    for key in ("scenes", "choices"):
        if not isinstance(study[key], Mapping) or not study[key]:
            raise ConfigError(f"variants.{key}: expected a non-empty mapping, got "
                              f"{describe(study[key])}")
    for name in REQUIRED_SCENES:
        if name not in study["scenes"]:
            raise ConfigError(f"variants.scenes.{name}: missing (the scores need the scenes "
                              f"{', '.join(REQUIRED_SCENES)})")
    for name, scene in study["scenes"].items():
        if not SAFE_NAME.match(str(name)):
            raise ConfigError(f"variants.scenes.{name}: the name must match {SAFE_NAME.pattern}")
        check_keys(scene, f"variants.scenes.{name}", SCENE_KEYS, ("substrate",),
                   expected=f"a mapping of {', '.join(SCENE_KEYS)}")
    for name, choice in study["choices"].items():
        if not SAFE_NAME.match(str(name)):
            raise ConfigError(f"variants.choices.{name}: the name must match {SAFE_NAME.pattern} "
                              "(it becomes a directory name)")
        if choice is not None and not isinstance(choice, Mapping):
            raise ConfigError(f"variants.choices.{name}: expected a mapping of parameter -> "
                              f"value (or {{}}), got {describe(choice)}")
        pset = (choice or {}).get("parameter_set")
        if pset is not None:
            sets = config.get("parameter_sets") or {}
            if not isinstance(pset, str) or pset not in sets:
                raise ConfigError(f"variants.choices.{name}.parameter_set: expected a name under "
                                  f"parameter_sets: ({', '.join(sets) or 'none'}), got {describe(pset)}")
            per_substrate = [k for k in (sets[pset] or {}) if k in (config.get("substrates") or {})]
            if per_substrate:
                raise ConfigError(f"variants.choices.{name}.parameter_set: {pset!r} has per-substrate "
                                  f"values ({', '.join(per_substrate)}); a choice carries a set shared "
                                  "by every substrate (run a per-substrate set as a config overlay)")
        for scene, sc in study["scenes"].items():
            for key in choice or {}:
                if key != "parameter_set" and key in (sc.get("grid") or {}):
                    raise ConfigError(f"variants.choices.{name}.{key}: {key!r} is a grid key of "
                                      f"scene {scene!r}; a choice may not override what a scene varies")
    score = study.get("score") or {}
    check_keys(score, "variants.score", SCORE_KEYS)
    for name, block in variant_blocks(config).items():
        label = "experiments." + name.replace("/", ".")
        block = {k: v for k, v in block.items() if k != "first_seed"}   # leadercells.planning.seeds checks it
        try:
            validate_experiments({**config, "experiments": {label.split(".", 1)[1]: block}})
        except ConfigError as err:
            _, choice, scene = name.split("/")
            msg = str(err).replace(label, f"variants (choice {choice}, scene {scene})")
            raise ConfigError(msg) from None
