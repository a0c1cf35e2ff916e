"""The event analysis over run files: each run read and analysed (in worker processes if asked),
then combined."""

from __future__ import annotations

from .aggregate import combine
from .analyse import analyse_run
from .runfile import run_arrays


def _analyse_file(job) -> dict:
    from ...core.io import read_dataset

    path, name, cfg = job
    try:
        return analyse_run(run_arrays(read_dataset(path), name), cfg)
    except Exception as err:
        raise RuntimeError(f"{path}: event analysis failed: {err}") from err


def map_run_files(job, paths: list, names: list, cfg: dict, processes: int = 1) -> list:
    """[job((path, name, cfg)) for each run file], in the order of ``paths``, on ``processes``
    forked worker processes (one run per task; the same list for any ``processes``)."""
    if len(paths) != len(names):
        raise ValueError(f"{len(paths)} run files but {len(names)} names")
    jobs = [(str(p), n, cfg) for p, n in zip(paths, names)]
    if processes > 1 and len(jobs) > 1:
        import multiprocessing as mp

        with mp.get_context("fork").Pool(min(processes, len(jobs))) as pool:
            return pool.map(job, jobs, chunksize=1)
    return [job(j) for j in jobs]


def analyse_files(paths: list, names: list, cfg: dict, processes: int = 1) -> dict:
    """``combine`` of ``analyse_run`` over the run files ``paths`` named ``names``, on
    ``processes`` worker processes. Each run's controls come from its own streams (keyed by its
    name), so the result is the same for any ``processes`` and any order of the runs."""
    from ...core.io import read_dataset

    results = map_run_files(_analyse_file, paths, names, cfg, processes)
    where = dict(zip(names, paths))
    return combine(results, cfg, lambda name: run_arrays(read_dataset(where[name]), name))
