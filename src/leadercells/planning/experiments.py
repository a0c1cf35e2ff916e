"""Experiments: fan each `experiments:` block of the config out into runs.

A block names one or more substrates, a number of seeds, how many hours to simulate, what to record,
an optional `set:` (fixed model-parameter overrides), an optional `grid:` (model parameter ->
list of levels; the runs cover the cartesian product of the grid levels) and an optional
`common_random_numbers:` (default false; see `run_stream`). Each run is one
simulation and one netCDF file, `results/{experiment}/runs/{name}.nc`, whose stem spells out what
makes it different, e.g. `33kPa_Fmax-2100_seed3`.

This module only reads the config: the workflow (Snakefile, workflow/scripts/) and notebooks use it
to enumerate runs and to label them in tables; it needs only the config. Checking a config is
``leadercells.planning.validation``.
"""

from __future__ import annotations

import fnmatch
import itertools
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from ..config.levels import format_level
from ..config.params import ConfigError, packaged_schema
from ..core.frames import record_frames as _frames
from ..model.streams import point_stream
from .fingerprint import fingerprint, section
from .schema import result_folders
from .seeds import block_seeds

__all__ = [
    "EXPERIMENT_KEYS",
    "RESERVED_NAMES",
    "WORKFLOW_FOLDERS",
    "reserved_name",
    "RECORD_MODES",
    "Run",
    "expand_experiments",
    "DERIVED_BLOCKS",
    "experiment_block",
    "experiment_run",
    "experiment_runs",
    "factors",
    "find_run",
    "point_name",
    "point_runs",
    "simulate_batches",
    "group_column",
    "level_label",
    "meta_columns",
    "record_frames",
    "register_blocks",
    "run_stream",
    "stats_block",
    "run_fingerprint",
    "run_meta",
    "snapshot_times",
    "substrates_of",
]

_EXPERIMENT = packaged_schema()["$defs"]["experiment"]
#: Keys an experiment block may have: the schema's `experiment` (it also says which it must have).
EXPERIMENT_KEYS = tuple(_EXPERIMENT["properties"])
#: `record: full` keeps every `record_interval` frame; `snapshots` only the frames analysis reads.
RECORD_MODES = tuple(_EXPERIMENT["properties"]["record"]["enum"])

# Experiment names and string levels become path components: keep them portable.
SAFE_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$")
SAFE_LEVEL = re.compile(r"^[A-Za-z0-9.+_-]+$")
#: results/<name>/ folders the default workflow writes whatever the config says (the events,
#: figures, morphology, reproduction stages, and the logs and benchmarks of every rule).
WORKFLOW_FOLDERS = ("benchmarks", "events", "figures", "logs", "morphology", "reproduction")
#: results/<name>/ folders an experiment may not be named after: the workflow's own, then those
#: each study's schema block declares (`x-results:`; names or patterns such as `robustness_*`),
#: so that a new study reserves its folder with its schema block alone.
RESERVED_NAMES = WORKFLOW_FOLDERS + result_folders()


def reserved_name(name: str) -> str | None:
    """The entry of ``RESERVED_NAMES`` that ``name`` matches (a name or a shell pattern), or None."""
    return next((r for r in RESERVED_NAMES if fnmatch.fnmatchcase(name, r)), None)


@dataclass(frozen=True)
class Run:
    """One simulation of an experiment.

    experiment: name of the `experiments:` block.
    substrate: name of the `substrates:` block.
    seed: random seed (`leadercells.planning.seeds.block_seeds`: 0 .. seeds-1, or from the block's first_seed).
    grid: this run's grid levels, parameter -> value, in the block's grid order ({} without grid).
    overrides: the block's `set:` merged with `grid` (grid wins), handed to the simulator.
    hours: simulated time (h).
    record: 'full' or 'snapshots'.
    name: file stem, e.g. `33kPa_Fmax-2100_seed3`.
    path: `results/{experiment}/runs/{name}.nc`.
    stream: the random-stream index handed to the simulator (`run_stream`).
    """

    experiment: str
    substrate: str
    seed: int
    grid: dict = field(hash=False)
    overrides: dict = field(hash=False)
    hours: float
    record: str
    name: str
    path: str
    stream: int = 0


def substrates_of(block: Mapping) -> list[str]:
    """The block's `substrate:` as a list."""
    sub = block["substrate"]
    return [sub] if isinstance(sub, str) else list(sub)


def grid_points(block: Mapping) -> list[dict]:
    grid = block.get("grid") or {}
    keys = list(grid)
    return [dict(zip(keys, levels)) for levels in itertools.product(*(grid[k] for k in keys))]


def _run_name(substrate: str, grid: Mapping, seed: int) -> str:
    parts = [substrate] + [f"{k}-{format_level(v)}" for k, v in grid.items()] + [f"seed{seed}"]
    return "_".join(parts)


#: The studies' derived blocks: functions config -> {experiment name: block}, in lookup order.
#: Planning never imports a study; ``leadercells.blocks`` registers each study's function here.
DERIVED_BLOCKS: list[Callable[[Mapping], Mapping]] = []


def register_blocks(derive: Callable[[Mapping], Mapping]) -> Callable[[Mapping], Mapping]:
    """Register a study's derived blocks (config -> {experiment name: block}); returns it."""
    if derive not in DERIVED_BLOCKS:
        DERIVED_BLOCKS.append(derive)
    return derive


def experiment_block(config: Mapping, experiment: str) -> Mapping:
    """The block of a named experiment: one of `experiments:` or one a study derives (the
    variant study's pairs, the robustness study's copies: ``DERIVED_BLOCKS``)."""
    blocks = config.get("experiments") or {}
    if experiment in blocks:
        return blocks[experiment]
    for derived in DERIVED_BLOCKS:
        found = derived(config)
        if experiment in found:
            return found[experiment]
    raise KeyError(f"no experiment named {experiment!r} (experiments: {', '.join(blocks)})")


def run_stream(point: Mapping, common: bool = False) -> int:
    """The random-stream index of the runs at grid point `point` (parameter -> level).

    The simulator keys its generators by (seed, substrate, stream), so runs that differ in seed
    or substrate never share streams. With `common` (an experiment's `common_random_numbers:
    true`), or without a grid, the stream is 0: the same seed's runs at every level then share
    their seeding, noise and division streams. Otherwise it is the CRC-32 of the grid point
    written as `key=level` pairs sorted by key and joined by commas (levels as in file names, e.g.
    'Fcable=800,Fmax=2100'): a pure function of the point, independent of the other levels and of
    their order, so each level gets independent streams and a run stays a function of config and
    seed.
    """
    if common or not point:
        return 0
    return point_stream([(k, format_level(v)) for k, v in point.items()])


def stats_block(config: Mapping, experiment: str) -> str | None:
    """'seed' if the experiment asks for common random numbers (its statistics are then blocked
    by seed: repeated-measures ANOVA and paired tests), else None (independent runs)."""
    return "seed" if experiment_block(config, experiment).get("common_random_numbers") else None


def experiment_runs(config: Mapping, experiment: str) -> list[Run]:
    """The runs of one experiment block: substrate x grid x seed, in that nesting order."""
    block = experiment_block(config, experiment)
    fixed = dict(block.get("set") or {})
    # a derived block's per-substrate values (a robustness overlay) stand below set and grid
    per_substrate = block.get("substrate_set") or {}
    common = bool(block.get("common_random_numbers", False))
    runs = []
    for substrate in substrates_of(block):
        for point in grid_points(block):
            for seed in block_seeds(block):
                name = _run_name(substrate, point, seed)
                runs.append(Run(
                    experiment=experiment,
                    substrate=substrate,
                    seed=seed,
                    grid=dict(point),
                    overrides={**dict(per_substrate.get(substrate) or {}), **fixed, **point},
                    hours=float(block["hours"]),
                    record=block["record"],
                    name=name,
                    path=f"results/{experiment}/runs/{name}.nc",
                    stream=run_stream(point, common),
                ))
    return runs


def expand_experiments(config: Mapping) -> list[Run]:
    """Every run of every experiment block, in config order."""
    return [run for exp in (config.get("experiments") or {}) for run in experiment_runs(config, exp)]


def find_run(config: Mapping, experiment: str, name: str) -> Run:
    """The run of `experiment` whose file stem is `name` (KeyError if there is none)."""
    for run in experiment_runs(config, experiment):
        if run.name == name:
            return run
    raise KeyError(f"experiment {experiment!r} has no run named {name!r}")


def point_name(run: Run) -> str:
    """The run's grid point as a file-name stem: its name without the seed, e.g.
    `33kPa_Fmax-2100` for `33kPa_Fmax-2100_seed3`."""
    return _run_name(run.substrate, run.grid, 0).rsplit("_seed", 1)[0]


def point_runs(config: Mapping, experiment: str, point: str) -> list[Run]:
    """The runs (every seed) of one grid point of `experiment` (KeyError if there are none):
    what one job of the workflow's simulate rule makes, in one process."""
    runs = [run for run in experiment_runs(config, experiment) if point_name(run) == point]
    if not runs:
        raise KeyError(f"experiment {experiment!r} has no grid point named {point!r}")
    return runs


def simulate_batches(experiments: Mapping[str, list[Run]]) -> dict[tuple[int, ...], list[str]]:
    """Experiments grouped by the seeds of their grid points: seeds tuple -> experiment names.

    `experiments` maps each experiment to its runs. The workflow defines one simulate rule per
    seed tuple, whose job makes the files of every seed of one grid point (a rule's outputs
    are a fixed list of file patterns). Raises ConfigError if an experiment's grid points
    differ in their seeds.
    """
    out: dict[tuple[int, ...], list[str]] = {}
    for exp, runs in experiments.items():
        per_point: dict[str, list[int]] = {}
        for run in runs:
            per_point.setdefault(point_name(run), []).append(run.seed)
        seeds = {tuple(v) for v in per_point.values()}
        if len(seeds) != 1:
            raise ConfigError(f"experiments.{exp}: its grid points have different seeds")
        out.setdefault(seeds.pop(), []).append(exp)
    return out


def snapshot_times(config: Mapping, hours: float) -> list[float]:
    """Frames for `record: snapshots`: what the 16 h measurements read, plus the last frame.

    [0, measure_time - piv_interval, measure_time], and `hours` if the run goes on longer.
    """
    analysis = config["analysis"]
    return _frames(hours, analysis["measure_time"], analysis["piv_interval"])


def record_frames(run: Run, config: Mapping) -> str | list[float]:
    """The `record=` argument of `leadercells.simulate` for this run."""
    return "full" if run.record == "full" else snapshot_times(config, run.hours)


def run_fingerprint(run: Run, config: Mapping) -> dict:
    """Everything in the config that decides this run's file (the workflow's rerun trigger).

    The model block, the substrate block, the overrides, seed, stream, hours and the recorded
    frames: a config change reruns exactly the runs it touches.
    """
    return fingerprint(model=section(config, "model"),
                       substrate={run.substrate: section(config, "substrates", run.substrate)},
                       overrides=dict(run.overrides), seed=run.seed, stream=run.stream,
                       hours=run.hours, record=record_frames(run, config))


def factors(config: Mapping, experiment: str) -> list[str]:
    """What varies between the runs of an experiment besides the seed.

    'substrate' if the block names more than one, then the grid keys in order.
    """
    block = experiment_block(config, experiment)
    out = ["substrate"] if len(substrates_of(block)) > 1 else []
    return out + list(block.get("grid") or {})


def group_column(config: Mapping, experiment: str) -> str:
    """The summary column that tells the groups apart for statistics and box plots.

    The single varying factor; 'level' (the combined label) if several vary; 'substrate' if
    nothing but the seed varies.
    """
    f = factors(config, experiment)
    if len(f) == 1:
        return f[0]
    return "level" if f else "substrate"


def level_label(run: Run, config: Mapping) -> str:
    """The combined level of a run, e.g. 'Fmax=2100, Fcable=800' or '21kPa, beta=30'."""
    parts = []
    for key in factors(config, run.experiment):
        parts.append(run.substrate if key == "substrate" else f"{key}={format_level(run.grid[key])}")
    return ", ".join(parts) if parts else run.substrate


def meta_columns(config: Mapping, experiment: str) -> list[str]:
    """The identifying (non-measurement) columns of `results/{experiment}/summary.csv`."""
    block = experiment_block(config, experiment)
    cols = ["experiment", "substrate", "seed", "run"] + list(block.get("grid") or {})
    if group_column(config, experiment) == "level":
        cols.append("level")
    return cols


def run_meta(run: Run, config: Mapping) -> dict:
    """The identifying columns of this run's summary row (see `meta_columns`)."""
    row = {"experiment": run.experiment, "substrate": run.substrate, "seed": run.seed,
           "run": run.name, **run.grid}
    if group_column(config, run.experiment) == "level":
        row["level"] = level_label(run, config)
    return row


def experiment_run(config: Mapping, experiment: str, point: Mapping[str, Any], seed: int,
                   substrate: str | None = None) -> Run:
    """The run of ``experiment`` at grid ``point`` (parameter -> level, every grid key) with
    ``seed``, on ``substrate`` (needed only if the experiment has several). Raises ConfigError
    naming what does not match and what would."""
    try:
        runs = experiment_runs(config, experiment)
    except KeyError as err:
        raise ConfigError(f"--experiment: {err.args[0]}") from None
    grid_keys = list(runs[0].grid) if runs else []
    extra = [k for k in point if k not in grid_keys]
    if extra:
        raise ConfigError(f"--point: {extra[0]!r} is not a grid key of experiment {experiment!r} "
                          f"(grid keys: {', '.join(grid_keys) or 'none'})")
    missing = [k for k in grid_keys if k not in point]
    if missing:
        levels = sorted({format_level(r.grid[missing[0]]) for r in runs}, key=lambda s: (len(s), s))
        raise ConfigError(f"--point: experiment {experiment!r} needs {missing[0]}=LEVEL "
                          f"(levels: {', '.join(levels)})")
    subs = list(dict.fromkeys(r.substrate for r in runs))
    if substrate is None and len(subs) > 1:
        raise ConfigError(f"--substrate: experiment {experiment!r} runs {', '.join(subs)}; name one")
    want = {k: format_level(v) for k, v in point.items()}
    for r in runs:
        if ((substrate is None or r.substrate == substrate) and r.seed == int(seed)
                and {k: format_level(v) for k, v in r.grid.items()} == want):
            return r
    raise ConfigError(f"experiment {experiment!r} has no run at "
                      f"{', '.join(f'{k}={v}' for k, v in want.items()) or 'its one point'}"
                      f"{'' if substrate is None else f' on {substrate}'} with seed {seed} "
                      f"(seeds 0-{max(r.seed for r in runs)}; substrates {', '.join(subs)})")
