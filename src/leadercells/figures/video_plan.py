"""The supplementary videos a config asks for (its ``videos:`` block), checked before any job.

Each entry of ``videos:`` names one video, ``results/videos/<name>.mp4``, drawn from one run of
the ``substrates`` experiment: ``substrate`` (required), ``quantity`` (required: a field of the
field frames), ``seed`` (default: the experiment's first seed), ``fps`` (default 12), ``arrows``
(velocity arrows over the field, default false) and ``leaders`` (leader cells marked, default
false). This module reads the config only; it does not import matplotlib.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass

from ..planning.experiments import experiment_runs
from ..config.params import ConfigError

EXPERIMENT = "substrates"
#: the field-frame variables a video can show (leadercells.figures.videos.QUANTITIES)
QUANTITY_NAMES = ("vorticity", "divergence", "order", "density_rel", "speed")
KEYS = ("substrate", "quantity", "seed", "fps", "arrows", "leaders")
DEFAULT_FPS = 12
_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$")


@dataclass(frozen=True)
class Video:
    """One video: its name, output path, the run it is drawn from and how."""

    name: str
    path: str
    run: str
    substrate: str
    seed: int
    quantity: str
    fps: int
    arrows: bool
    leaders: bool


def _integer(where: str, value, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise ConfigError(f"{where}: expected an integer >= {minimum}, got {value!r}")
    return value


def _flag(where: str, value) -> bool:
    if not isinstance(value, bool):
        raise ConfigError(f"{where}: expected true or false, got {value!r}")
    return value


def video_plan(config: Mapping) -> dict[str, Video]:
    """{name: Video} for every entry of the config's ``videos:`` block ({} without one, and {}
    if the config has no ``substrates`` experiment).

    Raises ConfigError naming the key on an unknown key, a missing substrate or quantity, a
    substrate or seed that the ``substrates`` experiment does not run, or a bad fps/flag.
    """
    block = config.get("videos") or {}
    if not isinstance(block, Mapping):
        raise ConfigError(f"videos: expected a mapping of video name -> settings, got {block!r}")
    if EXPERIMENT not in (config.get("experiments") or {}):
        # like the figures, planned only with the experiment they need (a config that replaces
        # the experiments still carries the default videos: block)
        return {}
    runs = experiment_runs(config, EXPERIMENT) if block else []
    plan = {}
    for name, spec in block.items():
        where = f"videos.{name}"
        if not _NAME.match(str(name)):
            raise ConfigError(f"{where}: the video name must match {_NAME.pattern}")
        if not isinstance(spec, Mapping):
            raise ConfigError(f"{where}: expected a mapping of {', '.join(KEYS)}, got {spec!r}")
        unknown = sorted(set(spec) - set(KEYS))
        if unknown:
            raise ConfigError(f"{where}.{unknown[0]}: unknown video key (allowed: {', '.join(KEYS)})")
        for key in ("substrate", "quantity"):
            if key not in spec:
                raise ConfigError(f"{where}.{key}: missing (required: substrate, quantity)")
        substrate, quantity = str(spec["substrate"]), spec["quantity"]
        seeds = sorted(r.seed for r in runs if r.substrate == substrate)
        if not seeds:
            have = sorted({r.substrate for r in runs})
            raise ConfigError(f"{where}.substrate: {substrate!r} is not run by the {EXPERIMENT} "
                              f"experiment (it runs {have})")
        if quantity not in QUANTITY_NAMES:
            raise ConfigError(f"{where}.quantity: expected one of {list(QUANTITY_NAMES)}, "
                              f"got {quantity!r}")
        seed = _integer(f"{where}.seed", spec.get("seed", seeds[0]), 0)
        if seed not in seeds:
            raise ConfigError(f"{where}.seed: the {EXPERIMENT} experiment runs seeds {seeds} of "
                              f"{substrate}, got {seed}")
        run = next(r for r in runs if r.substrate == substrate and r.seed == seed)
        plan[str(name)] = Video(
            name=str(name), path=f"results/videos/{name}.mp4", run=run.path, substrate=substrate,
            seed=seed, quantity=quantity,
            fps=_integer(f"{where}.fps", spec.get("fps", DEFAULT_FPS), 1),
            arrows=_flag(f"{where}.arrows", spec.get("arrows", False)),
            leaders=_flag(f"{where}.leaders", spec.get("leaders", False)))
    return plan
