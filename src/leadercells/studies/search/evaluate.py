"""Runs evaluated in process: simulate, measure at analysis.measure_time, return a summary row.

The searches (sensitivity screen, calibration) run hundreds of short runs; each is simulated with
only the frames the measurements read (`experiments.snapshot_times`), measured as the workflow's
summary rule measures (`leadercells.measure.summary.measure_summary`: the section-9 observables
and the morphology columns) and never written to disk. A `Task` is one run; `run_tasks` runs a list of them in this process or
in a pool of processes, each task a pure function of its fields, so the rows do not depend on the
pool.
"""

from __future__ import annotations

import concurrent.futures
import multiprocessing
import sys
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field

from ...measure.columns import OBSERVABLES
from ...measure.summary import measure_summary
from ...planning.experiments import snapshot_times

__all__ = ["OBSERVABLES", "Progress", "Task", "chunks", "make_pool", "run_task",
           "run_tasks"]



@dataclass(frozen=True)
class Task:
    """One run: substrate, seed, stream, hours, model overrides, and labels copied to its row."""

    substrate: str
    seed: int
    hours: float
    overrides: dict = field(hash=False)
    stream: int = 0
    labels: dict = field(default_factory=dict, hash=False)


def run_task(config: Mapping, task: Task) -> dict:
    """Simulate and measure one task: its labels, substrate, seed, the measurements, `status`
    ('ok', or 'unstable' with the measurements missing when the run went numerically unstable)
    and `wall_s`."""
    from ...core.simulate import NumericalInstability, simulate

    t0 = time.perf_counter()
    row = {**task.labels, "substrate": task.substrate, "seed": task.seed}
    try:
        ds = simulate(substrate=task.substrate, seed=task.seed, hours=task.hours, config=config,
                      overrides=task.overrides, record=snapshot_times(config, task.hours),
                      stream=task.stream)
    except NumericalInstability as err:
        row.update(status="unstable", error=str(err).split(";")[0])
    else:
        row.update(measure_summary(ds, config["analysis"]), status="ok")
    row["wall_s"] = time.perf_counter() - t0
    return row


def _pool_run(args):
    config, task = args
    return run_task(config, task)


def run_tasks(config: Mapping, tasks: Sequence[Task], processes: int = 1,
              progress: Callable[[int, int, dict], None] | None = None,
              pool: concurrent.futures.Executor | None = None) -> list[dict]:
    """The rows of `tasks`, in task order. processes > 1 (or `pool`): a process pool
    (`make_pool`). progress(done, total, row) after each task."""
    rows: list[dict | None] = [None] * len(tasks)
    if processes <= 1 and pool is None:
        for i, task in enumerate(tasks):
            rows[i] = run_task(config, task)
            if progress:
                progress(i + 1, len(tasks), rows[i])
        return rows
    own = pool is None
    ex = pool or make_pool(processes)
    try:
        futures = {ex.submit(_pool_run, (config, task)): i for i, task in enumerate(tasks)}
        for done, fut in enumerate(concurrent.futures.as_completed(futures), 1):
            rows[futures[fut]] = fut.result()
            if progress:
                progress(done, len(tasks), rows[futures[fut]])
    finally:
        if own:
            ex.shutdown(cancel_futures=True)
    return rows


def make_pool(processes: int) -> concurrent.futures.ProcessPoolExecutor:
    """A pool of `processes` worker processes, forked where the platform can (a spawned worker
    would re-run a workflow script, its main module), spawned elsewhere. A run depends only on
    its task (its generators are seeded from seed, substrate and stream), so nothing a worker
    inherits changes a row."""
    methods = multiprocessing.get_all_start_methods()
    ctx = multiprocessing.get_context("fork" if "fork" in methods else "spawn")
    return concurrent.futures.ProcessPoolExecutor(max_workers=processes, mp_context=ctx)


def chunks(items: Iterable, index: int, count: int) -> list:
    """Every `count`-th item from `index` (the items of chunk `index` of `count`)."""
    return list(items)[index::count]


class Progress:
    """A progress line a person can follow: `label: done/total <unit>, s per <unit>, elapsed,
    eta`, printed to stdout (the job's log) and to the terminal (sys.__stderr__), at most every
    `every` seconds and at the end. `start`: items done before this process began (a resumed
    study), left out of the rate."""

    def __init__(self, label: str, total: int, every: float = 20.0, start: int = 0,
                 unit: str = "runs"):
        self.label, self.total, self.every, self.start = label, total, every, start
        self.unit = unit
        self.t0 = self.last = time.perf_counter()

    def line(self, done: int, extra: str = "") -> str:
        el = time.perf_counter() - self.t0
        new = max(done - self.start, 0)
        rate = el / new if new else float("nan")
        eta = rate * (self.total - done) if new else float("nan")
        return (f"{self.label}: {done}/{self.total} {self.unit}, {rate:.2f} s per "
                f"{self.unit.rstrip('s')}, elapsed "
                f"{el / 60:.1f} min, eta {eta / 60:.1f} min" + (f"; {extra}" if extra else ""))

    def __call__(self, done: int, total: int | None = None, row: dict | None = None,
                 extra: str = "") -> None:
        now = time.perf_counter()
        if now - self.last < self.every and done < self.total:
            return
        self.last = now
        text = self.line(done, extra)
        print(text, flush=True)
        if sys.stdout is not sys.__stdout__ and sys.__stderr__ is not None:
            print(text, file=sys.__stderr__, flush=True)
