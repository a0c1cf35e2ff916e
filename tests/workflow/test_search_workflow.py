"""The search targets of the workflow end to end on a tiny config (tests/data/tiny_search.yaml):
`snakemake --cores 2 sensitivity calibrate`, the best trial's overlay planned by the default
pipeline, and bad blocks stopped before any job with the key named. (Resume is tested in process,
tests/studies/calibration/test_study.py; the pool of a trial's runs in
tests/studies/search/test_evaluate.py.)"""

from __future__ import annotations

import copy

import pandas as pd
import pytest
import yaml
from testkit import ROOT
from testkit.workflow import planned_jobs, snakemake, tiny_search_config, workdir


def test_sensitivity_and_calibrate_end_to_end(tmp_path):
    work = workdir(tmp_path, tiny_search_config())
    result = snakemake(work, "--cores", "2", "sensitivity", "calibrate")
    assert result.returncode == 0, (result.stdout + result.stderr)[-4000:]
    res = work / "results"

    idx = pd.read_csv(res / "sensitivity" / "indices.csv")
    assert list(idx.columns[:5]) == ["parameter", "observable", "substrate", "mu", "mu_star"]
    assert len(idx) == 3 * 9 * 2                       # parameters x observables x substrates
    assert set(idx["parameter"]) == {"Fmax", "Fcable", "F0"}
    lead = idx[idx["observable"] == "normalised_area"]
    assert lead["mu_star"].notna().all() and (lead["n_runs"] == 2 * 4).all()
    runs = pd.read_csv(res / "sensitivity" / "runs.csv")
    assert len(runs) == 2 * 4 * 2 and set(runs["seed"]) == {10000}
    assert "sensitivity chunk 1/2: 8/8 runs" in (res / "logs" / "sensitivity" / "chunk0.log").read_text()

    trials = pd.read_csv(res / "calibration" / "trials.csv")
    assert list(trials["state"]) == ["COMPLETE"] * 3
    assert list(trials["stage"]) == ["calibration.border"] * 2 + ["calibration.joint"]
    assert trials.loc[0, "x_U3"] == 0.0 and trials.loc[0, "table2"]   # trial 0: Table 2
    assert trials.loc[1, "x_U3"] == 0.0                # stage border holds U3 at Table 2
    race = pd.read_csv(res / "calibration" / "race.csv")
    assert set(race["seeds"]) == {"10002-10003"}       # new seeds, after the search's 10000-10001
    # the shipped form: best.yaml's overlay under a generated header naming each part's bound
    from leadercells.studies.calibration.shipped import overlay_body
    shipped = (res / "calibration" / "calibrated.yaml").read_text()
    best_yaml = (res / "calibration" / "best.yaml").read_text()
    assert overlay_body(shipped) == overlay_body(best_yaml) and overlay_body(shipped).startswith("substrates:")
    assert f"# Trial {int(trials.loc[trials['best'], 'trial'].iloc[0])}: " in shipped
    assert "claim1_top " in shipped and "(bound " in shipped
    assert race["table2"].any() and trials["best"].sum() == 1
    raced = trials.dropna(subset=["race0_n_seeds"])
    assert set(raced["trial"]) == set(race["trial"])
    for col in ("loss", "held", "tie", "claims_loss", "distance", "margin_claim6_flat",
                "estimate_claim6_flat", "term_claim1_top",
                "constraint_fingers", "constraint_stable", "Fmax@21kPa", "U3@9.4kPa"):
        assert col in trials
    assert (trials["n_runs"] == 7 * 2).all()
    best = yaml.safe_load((res / "calibration" / "best.yaml").read_text())
    assert set(best["substrates"]) == {"9.4kPa", "21kPa", "33kPa"}
    assert set(best["experiments"]) == {"fcable_sweep"}            # it fixes Fmax; Fcable not calibrated
    for png in ("sensitivity.png", "calibration.png", "calibration_frames.png"):
        assert (res / "figures" / png).stat().st_size > 10_000
    log = (res / "logs" / "calibration" / "worker0.log").read_text()
    assert "calibration worker 0, stage border: 2/2 trials" in log
    assert "calibration worker 0, stage joint: 1/1 trials" in log

    # the overlay runs with the default pipeline: it plans the same jobs with the new values
    plan = snakemake(work, "-n", "--cores", "2", "--configfile", str(res / "calibration" / "best.yaml"))
    assert plan.returncode == 0, plan.stderr[-3000:]
    jobs = planned_jobs(plan.stdout + plan.stderr)
    # one simulate job per grid point (rules simulate_<first>_<last>, every seed of a point)
    assert sum(v for k, v in jobs.items() if k.startswith("simulate_")) == 14 // 2



# One case per validator the Snakefile calls for the searches; the others are unit-tested.
@pytest.mark.parametrize("edit, key", [
    (lambda c: c["seed_ranges"].update(search={"first": 3, "last": 30}), "seed_ranges.search"),
    (lambda c: c["calibration"]["loss"]["claims"].append("claim9_top"),
     "calibration.loss.claims[5]"),
])
def test_a_bad_search_block_stops_before_any_job(tmp_path, edit, key):
    cfg = copy.deepcopy(yaml.safe_load((ROOT / "config" / "config.yaml").read_text()))
    edit(cfg)
    result = snakemake(workdir(tmp_path, cfg), "-n", "--cores", "2", "sensitivity")
    out = result.stdout + result.stderr
    assert result.returncode != 0
    assert key in out, out[-2000:]
    assert "Job stats" not in out


def test_the_search_targets_plan(tmp_path):
    result = snakemake(workdir(tmp_path), "-n", "--cores", "2", "sensitivity", "calibrate", "parent")
    assert result.returncode == 0, result.stderr[-3000:]
    jobs = planned_jobs(result.stdout + result.stderr)
    assert jobs["sensitivity_chunk"] == 8 and jobs["calibration_worker"] == 1
    # one simulate job per grid point: every parent scene's 7 points (3 seeds each), and the
    # default choice's 3 substrate points whose frames the parent's figure sets beside it
    assert jobs["simulate_10000_10002"] == (3 + 2 + 2) + 3
    assert not [k for k in jobs if k.startswith("simulate_") and k != "simulate_10000_10002"]
    out = result.stdout + result.stderr
    assert "results/variants/parent/substrates/runs/21kPa_seed10000.nc" in out
