"""Rule fingers_measure: the finger measure of every run of the fingers rule at 16 and 24 h: one
row per sheet and time (the FINGER_COLUMNS and the old protrusion count n_fingers), one per
protrusion, one per finger track (tips followed every 0.5 h), one per correlation bin."""
import os
import re

import numpy as np
import pandas as pd
from wfutil import logged, write_csv

import leadercells as lc
from leadercells.measure.finger_run import (
    correlation_curve,
    finger_lifetimes,
    fingers_of_run,
    protrusion_rows,
)
from leadercells.measure.morphology import morphology_of_run
from leadercells.measure.observables import frame_times

NAME = re.compile(r"(?P<fset>[a-z0-9]+)_(?P<substrate>[^_]+)_seed(?P<seed>\d+)\.nc$")

with logged(snakemake.log[0]):
    analysis = snakemake.params.analysis
    sheets, prots, tracks, corr = [], [], [], []
    for path in snakemake.input.runs:
        meta = NAME.search(os.path.basename(path)).groupdict()
        meta["seed"] = int(meta["seed"])
        ds = lc.io.read_dataset(path)
        for t in snakemake.params.times:
            row = {**meta, "time": t, **fingers_of_run(ds, t, analysis),
                   "n_fingers": morphology_of_run(ds, t, analysis)["n_fingers"]}
            sheets.append(row)
            prots += [{**meta, **p} for p in protrusion_rows(ds, t, analysis)]
            c = correlation_curve(ds, t, analysis)
            corr += [{**meta, "time": t, "R": r, "C": v, "pairs": int(n)}
                     for r, v, n in zip(c["R"], c["C"], c["pairs"])]
        times = [t for t in frame_times(ds) if abs(t * 2 - round(t * 2)) < 1e-6]   # every 0.5 h
        for k, tr in enumerate(finger_lifetimes(ds, analysis, times)):
            tracks.append({**meta, "track": k, "start": tr["start"], "end": tr["end"],
                           "lifetime": tr["lifetime"], "frames": tr["frames"],
                           "tip_x": float(tr["tips"][-1, 0]), "tip_y": float(tr["tips"][-1, 1])})
        print(path, {k: sheets[-1][k] for k in ("finger_count", "spike_count", "lobe_count")},
              flush=True)
    write_csv(pd.DataFrame(sheets), snakemake.output.sheets)
    write_csv(pd.DataFrame(prots), snakemake.output.protrusions)
    write_csv(pd.DataFrame(tracks, columns=["fset", "substrate", "seed", "track", "start", "end",
                                            "lifetime", "frames", "tip_x", "tip_y"]),
              snakemake.output.tracks)
    write_csv(pd.DataFrame(corr), snakemake.output.correlation)
    table = pd.DataFrame(sheets).groupby(["fset", "substrate", "time"])[
        ["finger_count", "spike_count", "lobe_count", "velocity_corr_length"]].agg(["mean", "std"])
    print(table.round(2).to_string())
    print("finite lifetimes:", np.round([t["lifetime"] for t in tracks], 2).tolist())
