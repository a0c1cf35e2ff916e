# Simulations, one job per grid point: a job runs every seed of the point in one process, so the
# fixed cost of a job (starting Python, importing numpy, scipy and xarray, about 1.5 s; see
# docs/workflow.md) is paid once per point instead of once per run. A rule's outputs are a fixed
# list of patterns, so there is one simulate rule per seed tuple (the default experiments share
# seeds 0-5; a study on other seeds gets its own rule); each is named simulate_<first>_<last>.
from leadercells.planning.experiments import point_runs, simulate_batches


def _point_spec(wc):
    """What decides the point's files: a config change reruns exactly the points it touches."""
    return [run_fingerprint(run, config) for run in point_runs(config, wc.experiment, wc.point)]


for _seeds, _experiments in simulate_batches(
    {e: experiment_runs(config, e) for e in ALL_EXPERIMENTS}
).items():

    rule:
        """The runs of grid point {point} of experiment {experiment}, every seed -> netCDF."""
        name:
            f"simulate_{_seeds[0]}_{_seeds[-1]}" if len(_seeds) > 1 else f"simulate_{_seeds[0]}"
        output:
            runs=expand("results/{{experiment}}/runs/{{point}}_seed{seed}.nc", seed=_seeds),
        wildcard_constraints:
            experiment="|".join(re.escape(e) for e in _experiments),
            point=r"[^/]+",
        params:
            spec=_point_spec,
        log:
            "results/logs/simulate/{experiment}/{point}.log",
        benchmark:
            "results/benchmarks/simulate/{experiment}/{point}.tsv"
        threads: 1
        conda:
            "../envs/leadercells.yaml"
        script:
            "../scripts/simulate.py"
