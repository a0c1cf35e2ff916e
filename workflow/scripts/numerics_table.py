"""Rule numerics_table: the jobs' rows -> table.csv (one row per run), settings.csv (one per
setting, with the Pareto flag), orders.csv (observed orders), stability.csv, traces.json."""
import json

import pandas as pd
from wfutil import atomic, logged, write_csv

from leadercells.studies.numerics import build_tables, study_plan

with logged(snakemake.log[0]):
    plan = study_plan(snakemake.config)
    inp, out = snakemake.input, snakemake.output
    tables = build_tables([pd.read_csv(p) for p in inp.pathwise],
                          [pd.read_csv(p) for p in inp.statistical], plan)
    for key in ("table", "settings", "orders", "stability"):
        write_csv(tables[key], out[key])
        print(f"{key}: {len(tables[key])} rows", flush=True)
    traces = [t for path in inp.traces for t in json.load(open(path))]
    with atomic(out.traces) as tmp, open(tmp, "w") as fh:
        json.dump(traces, fh)
