"""Rule robustness_claims: every claim on all the study's seeds and on every set of six of them
(studies.robustness.analysis.run_study), stamped with the checkout's commit; the look is a row of
the held-out ledger (leadercells.planning.ledger; a final look re-checked there first)."""
from pathlib import Path

import pandas as pd
from wfutil import logged, write_csv

from leadercells.claims.inputs import claim_inputs
from leadercells.measure.reference import as_reference
from leadercells.planning import ledger
from leadercells.planning.seeds import check_held_out, study_seeds
from leadercells.studies.robustness.analysis import run_study
from leadercells.studies.robustness.study import PREFIX, checkout_commit, load_overlay

with logged(snakemake.log[0]):
    config, p = snakemake.config, snakemake.params
    files = dict(snakemake.input.items())
    seeding = pd.read_csv(files.pop("seeding")) if "seeding" in files else None
    paper = as_reference(files.pop("reference"))["seeding"] if "reference" in files else None
    t = {k: pd.read_csv(v) for k, v in files.items()}
    seeds = list(study_seeds(config, "robustness"))
    final = bool(p.study.get("final", False))
    # two looks started at once: the second stops here (the ledger as it is now)
    (ledger.check_final if final else ledger.check_closed)(snakemake.wildcards.study, seeds)
    for k in ("substrates", "fmax", "fcable"):   # held-out seeds only (leadercells.planning.seeds)
        if k in t:
            check_held_out(config, t[k]["seed"], f"robustness ({files[k]})")
    inputs = claim_inputs(t, p.alpha, p.blocks, p.missing, p.bootstrap)
    out = run_study(inputs, seeds, seeding, paper, set_size=int(p.study["set_size"]),
                    resampled=int(p.study["resampled_sets"]), sets_seed=int(p.study["sets_seed"]),
                    processes=snakemake.threads, commit=checkout_commit(Path(snakemake.scriptdir)),
                    notes={int(k): v for k, v in p.notes.items()})
    print(out["robustness"][["claim", "verdict", "share", "verdict_strict", "share_strict", "settled",
                             "seeds_needed"]].to_string(), flush=True)
    for key in ("sets", "claims", "evidence", "settling"):
        write_csv(out[key], snakemake.output[key])
    write_csv(out["robustness"], snakemake.output.table)
    study = snakemake.wildcards.study
    overlay = load_overlay(config, study[len(PREFIX) + 1:]) if study != PREFIX else {}
    row = ledger.record(study, seeds, ledger.verdict_counts(out["robustness"]),
                        ledger.parameter_set(config, overlay), kind="final" if final else "look",
                        checkout=Path(snakemake.scriptdir))
    print(f"held-out ledger {ledger.ledger_path()}: {row}", flush=True)
