"""Rule leader_interventions: arms from replayed frames with common random numbers, and their
paired effects with intervals over runs (leadercells.studies.leaders.interventions); the arms'
time courses and spill-over onto untreated cells (studies.leaders.intervention_traces)."""
from wfutil import atomic, logged

from leadercells.studies.leaders.intervention_traces import trace_files
from leadercells.studies.leaders.interventions import effect_table, intervention_files

with logged(snakemake.log[0]):
    cfg = dict(snakemake.params.cfg)
    s = dict(snakemake.params.settings)
    table = intervention_files(list(snakemake.input.runs), list(snakemake.params.names), cfg,
                               processes=snakemake.threads)
    effects = effect_table(table, cfg["horizons_min"], s["bootstrap"], s["confidence"], s["seed"])
    print(effects.to_string(), flush=True)
    traces, spill = trace_files(list(snakemake.input.runs), list(snakemake.params.names),
                                list(snakemake.params.substrates), cfg,
                                processes=snakemake.threads)
    with atomic(snakemake.output.effects, snakemake.output.outcomes, snakemake.output.traces,
                snakemake.output.spillover) as (eff, out, tr, sp):
        effects.to_csv(eff, index=False)
        table.to_csv(out, index=False, compression="gzip")
        traces.to_csv(tr, index=False)
        spill.to_csv(sp, index=False)
