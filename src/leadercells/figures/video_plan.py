"""The supplementary videos a config asks for (its ``videos:`` block), checked before any job.

Each entry of ``videos:`` names one video, ``results/videos/<name>.mp4``, drawn from one run of
the ``substrates`` experiment: ``substrate`` (required), ``quantity`` (required: a field of the
field frames), ``seed`` (default: the experiment's first seed), ``fps`` (default 12), ``arrows``
(velocity arrows over the field, default false) and ``leaders`` (leader cells marked, default
false). This module reads the config only; it does not import matplotlib.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from ..config.params import ConfigError
from ..planning.experiments import experiment_runs
from ..planning.schema import check_block

EXPERIMENT = "substrates"
DEFAULT_FPS = 12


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


def video_plan(config: Mapping) -> dict[str, Video]:
    """{name: Video} for every entry of the config's ``videos:`` block ({} without one, and {}
    if the config has no ``substrates`` experiment).

    Raises ConfigError naming the key: the block against its part of the schema (keys, the
    quantity, fps, flags), then a substrate or seed that the ``substrates`` experiment does not run.
    """
    block = config.get("videos") or {}
    check_block(block, "videos")
    if EXPERIMENT not in (config.get("experiments") or {}):
        # like the figures, planned only with the experiment they need (a config that replaces
        # the experiments still carries the default videos: block)
        return {}
    runs = experiment_runs(config, EXPERIMENT) if block else []
    plan = {}
    for name, spec in block.items():
        where = f"videos.{name}"
        substrate, quantity = str(spec["substrate"]), spec["quantity"]
        seeds = sorted(r.seed for r in runs if r.substrate == substrate)
        if not seeds:
            have = sorted({r.substrate for r in runs})
            raise ConfigError(f"{where}.substrate: {substrate!r} is not run by the {EXPERIMENT} "
                              f"experiment (it runs {have})")
        seed = spec.get("seed", seeds[0])
        if seed not in seeds:
            raise ConfigError(f"{where}.seed: the {EXPERIMENT} experiment runs seeds {seeds} of "
                              f"{substrate}, got {seed}")
        run = next(r for r in runs if r.substrate == substrate and r.seed == seed)
        plan[str(name)] = Video(
            name=str(name), path=f"results/videos/{name}.mp4", run=run.path, substrate=substrate,
            seed=seed, quantity=quantity,
            fps=spec.get("fps", DEFAULT_FPS), arrows=spec.get("arrows", False),
            leaders=spec.get("leaders", False))
    return plan
