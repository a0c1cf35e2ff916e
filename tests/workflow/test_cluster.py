"""The workflow through a real SLURM cluster (docs/cluster.md, "Cluster"): every job submitted
with sbatch by snakemake-executor-plugin-slurm with the shipped profile, the outputs identical to a
local run; two calibration workers as two SLURM jobs sharing one journal; a job cancelled with
scancel and a worker killed at its time limit rerun by Snakemake, nothing half-written left.

Marked `cluster`: deselected by the default `pytest` (pyproject.toml addopts), run with

    tools/slurm-local.sh start          # or on a login node of a real cluster
    pytest -m cluster -n 0              # 25 min on 2 cores shared with other work
    tools/slurm-local.sh stop

and skipped with a one-line reason where no cluster answers sbatch. On a site with accounting,
account and partition: LEADERCELLS_SLURM_PROFILE names the profile that carries them (default
workflow/profiles/slurm-local, the one-node cluster's: status by squeue, no account).
"""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
from testkit import ROOT
from testkit.workflow import planned_jobs, snakemake, tiny_config, tiny_search_config, workdir

pytestmark = pytest.mark.cluster

PROFILE = ROOT / "workflow" / "profiles" / "slurm"
SITE = Path(os.environ.get("LEADERCELLS_SLURM_PROFILE",
                           ROOT / "workflow" / "profiles" / "slurm-local"))


def _why_no_cluster() -> str | None:
    if importlib.util.find_spec("snakemake_executor_plugin_slurm") is None:
        return "snakemake-executor-plugin-slurm is not installed (pip install -e '.[test]')"
    if shutil.which("sbatch") is None:
        return "no SLURM cluster: sbatch not found (tools/slurm-local.sh start)"
    try:
        r = subprocess.run(["sbatch", "--test-only", "--wrap", "true"], capture_output=True,
                           text=True, timeout=30)
    except subprocess.TimeoutExpired:
        return "no SLURM cluster: sbatch --test-only did not answer in 30 s"
    if r.returncode != 0:
        first = (r.stderr.strip().splitlines() or ["no output"])[-1]
        return f"no SLURM cluster answers sbatch ({first}; tools/slurm-local.sh start)"
    return None


@pytest.fixture(scope="module")
def cluster():
    why = _why_no_cluster()
    if why:
        pytest.skip(why)


def through_slurm(work: Path, *args, timeout=1800, popen=False):
    """The checkout's Snakefile run in `work` through SLURM: the shipped profile (workflow
    profile) and the site's (SITE: status command, account)."""
    cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"),
           "--directory", str(work), "--profile", str(SITE), "--workflow-profile", str(PROFILE),
           *args]
    if popen:
        return subprocess.Popen(cmd, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                text=True)
    return subprocess.run(cmd, cwd=work, capture_output=True, text=True, timeout=timeout)


def submitted(log: str) -> dict[str, str]:
    """SLURM job id -> rule of every job the executor submitted ('Job N has been submitted with
    SLURM jobid J (log: .../slurm_logs/rule_<rule>/...)')."""
    return dict(re.findall(r"submitted with SLURM jobid (\d+) \(log: \S*/slurm_logs/rule_(\w+)/", log))


def limit_minutes(limit: str) -> float:
    """squeue's time limit ([D-][H:]M:S, e.g. 10:00, 1:00:00, 1-00:00:00) in minutes."""
    days, _, rest = limit.rpartition("-")
    h, m, s = ([0, 0] + [int(v) for v in rest.split(":")])[-3:]
    return 1440 * int(days or 0) + 60 * h + m + s / 60


def slurm_jobs(ids) -> dict[str, dict]:
    """squeue's record of jobs `ids` (MinJobAge keeps finished ones): state, time limit (min)."""
    out = subprocess.run(["squeue", "--states=all", "-h", "-o", "%i|%T|%l|%k", "-j",
                          ",".join(ids)], capture_output=True, text=True, check=True).stdout
    jobs = {}
    for line in out.splitlines():
        jid, state, limit, comment = line.split("|")
        jobs[jid] = {"state": state, "limit_min": limit_minutes(limit), "comment": comment}
    return jobs


def running_job(comment_part: str, timeout=300) -> str:
    """The id of the first RUNNING job whose comment (rule_<rule>_wildcards_...) holds
    `comment_part`."""
    end = time.time() + timeout
    while time.time() < end:
        out = subprocess.run(["squeue", "-h", "-t", "RUNNING", "-o", "%i|%k"], capture_output=True,
                             text=True).stdout
        for line in out.splitlines():
            jid, comment = line.split("|", 1)
            if comment_part in comment:
                return jid
        time.sleep(1)
    raise AssertionError(f"no running SLURM job of {comment_part} within {timeout} s")


def cancel_midway(proc: subprocess.Popen, comment_part: str, ready, settle: float,
                  timeout=1800) -> tuple[str, str]:
    """scancel the first running job of `comment_part` once ready(job id) holds (at most 300 s)
    and `settle` seconds more, then wait for Snakemake (`proc`) to end, which must succeed.
    Returns (the cancelled job's id, Snakemake's output)."""
    try:
        victim = running_job(comment_part)
        for _ in range(600):
            if ready(victim):
                break
            time.sleep(0.5)
        time.sleep(settle)
        subprocess.run(["scancel", victim], check=True)
        out, _ = proc.communicate(timeout=timeout)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, out[-5000:]
    return victim, out


def no_temporaries(work: Path) -> list[Path]:
    return [p for p in (work / "results").rglob(".*tmp*")]


def workflow_config() -> dict:
    """The tiny workflow of tests/workflow/test_workflow.py::test_tiny_workflow_end_to_end."""
    cfg = tiny_config()
    del cfg["numerics"]
    cfg["videos"] = {"video1": cfg["videos"]["video1"]}
    return cfg


@pytest.fixture(scope="module")
def local_run(tmp_path_factory):
    """The tiny workflow run locally on 2 cores: the reference."""
    work = workdir(tmp_path_factory.mktemp("local"), workflow_config())
    t0 = time.time()
    result = snakemake(work, "--cores", "2", timeout=1800)
    assert result.returncode == 0, (result.stdout + result.stderr)[-4000:]
    print(f"local --cores 2: {time.time() - t0:.0f} s")
    return work


def compared_files(work: Path) -> list[Path]:
    """The files the comparison covers: every run file, every experiment's summary.csv and
    stats.csv, the claims table."""
    res = work / "results"
    files = sorted(res.glob("*/runs/*.nc")) + sorted(res.glob("*/summary.csv")) + \
        sorted(res.glob("*/stats.csv")) + [res / "reproduction" / "claims.csv"]
    return [p.relative_to(work) for p in files]


def test_tiny_workflow_through_slurm_is_identical_to_local(cluster, local_run, tmp_path):
    work = workdir(tmp_path, workflow_config())
    t0 = time.time()
    result = through_slurm(work)
    log = result.stdout + result.stderr
    assert result.returncode == 0, log[-5000:]
    print(f"through SLURM: {time.time() - t0:.0f} s")

    # every job but the target rule `all` went through sbatch, and SLURM ran each once, to the end
    jobs = planned_jobs(log)
    ids = submitted(log)
    assert sum(jobs.values()) - jobs["total"] - jobs["all"] == len(ids) > 20
    assert sorted(set(ids.values())) == sorted(k for k in jobs if k not in ("total", "all"))
    states = slurm_jobs(ids)
    assert {jid: s["state"] for jid, s in states.items()} == {jid: "COMPLETED" for jid in ids}

    files = compared_files(local_run)
    assert len([p for p in files if p.suffix == ".nc"]) == 14 and len(files) == 14 + 3 + 3 + 1
    assert compared_files(work) == files
    differ = [str(p) for p in files if (work / p).read_bytes() != (local_run / p).read_bytes()]
    assert not differ, differ
    assert not no_temporaries(work)


def test_a_job_cancelled_midway_is_rerun_with_twice_the_runtime(cluster, local_run, tmp_path):
    """scancel of a running simulate job: SLURM reports CANCELLED, Snakemake removes what the job
    left and submits it again (the profile's retries: 1, runtime 10 * attempt: 20 min)."""
    work = workdir(tmp_path, workflow_config())
    target = "results/substrates/summary.csv"
    logs = work / "results" / "logs" / "simulate" / "substrates"

    def simulating(victim):                       # the job's script has started (its log)
        point = re.search(r"substrates_(\S+)$", slurm_jobs([victim])[victim]["comment"]).group(1)
        return (logs / f"{point}.log").exists()

    victim, out = cancel_midway(through_slurm(work, target, popen=True),
                                "rule_simulate_0_1_wildcards_substrates_", simulating, settle=1.0)
    ids = submitted(out)
    states = slurm_jobs(ids)
    assert states[victim]["state"] == "CANCELLED" and states[victim]["limit_min"] == 10
    again = [j for j, s in states.items() if j != victim and s["comment"] == states[victim]["comment"]]
    assert len(again) == 1 and states[again[0]]["state"] == "COMPLETED"
    assert states[again[0]]["limit_min"] == 20                       # attempt 2
    assert sorted(s["state"] for s in states.values()) == ["CANCELLED"] + ["COMPLETED"] * 4
    mine = [p for p in compared_files(local_run) if str(p).startswith("results/substrates/")
            and p.name != "stats.csv"]                # the target: runs and summary, no stats
    assert len(mine) == 6 + 1
    for p in mine:
        assert (work / p).read_bytes() == (local_run / p).read_bytes(), p
    assert not no_temporaries(work)


def calibration_config(trials: int, workers: int) -> dict:
    """The tiny calibration (tests/data/tiny_search.yaml: 7 conditions x 2 seeds per trial), its
    runs 6 h long (about 7 s per trial on one core; a worker then outlives a 1-minute time limit),
    `trials` trials on `workers` workers of one thread."""
    cfg = tiny_search_config()
    for key in ("stages", "race"):       # one study (TPE with constant liar for two workers)
        cfg["calibration"].pop(key, None)
    cfg["calibration"].update(hours=6.0, trials=trials, workers=workers, threads=1,
                              startup_trials=2, sampler="tpe")
    return cfg


def trials_of(work: Path) -> pd.DataFrame:
    return pd.read_csv(work / "results" / "calibration" / "trials.csv")


def trial_columns(t: pd.DataFrame) -> list[str]:
    """What a trial is: its coordinates (x_<dimension>) and what they scored."""
    return [c for c in t.columns if c.startswith("x_")] + ["loss", "claims_loss", "distance",
                                                            "feasible"]


def test_two_calibration_workers_share_one_journal_and_a_cancelled_one_resumes(cluster, tmp_path):
    """Two workers, two SLURM jobs, one optuna journal; worker 1 cancelled during a trial. Every
    trial complete once (numbers and parameters distinct, the cancelled trial re-run as the same
    trial by worker 1's retry, no trial lost), the study at its target."""
    work = workdir(tmp_path, calibration_config(trials=12, workers=2))
    target = "results/calibration/trials.csv"
    journal = work / "results" / "calibration" / "study.journal"
    w1 = work / "results" / "logs" / "calibration" / "worker1.log"

    def in_second_trial(victim):                  # worker 1 has finished a trial, runs the next
        return w1.exists() and "calibration worker 1: " in w1.read_text()

    victim, out = cancel_midway(through_slurm(work, target, popen=True),
                                "rule_calibration_worker_wildcards_1", in_second_trial, settle=3.0)
    assert journal.exists()
    states = slurm_jobs(submitted(out))
    assert sorted(s["state"] for s in states.values()) == ["CANCELLED"] + ["COMPLETED"] * 3

    t = trials_of(work)
    done = t[t["state"] == "COMPLETE"]
    assert t["trial"].is_unique
    assert set(t["state"]) == {"COMPLETE"}              # the killed trial re-run, none left RUNNING
    assert len(done) == 12                             # the study's target, none run twice
    assert not done.duplicated(subset=[c for c in t.columns if c.startswith("x_")]).any()
    assert set(done["worker"]) == {0, 1}               # both workers ran trials into it
    cancelled = states[victim]
    again = [s for j, s in states.items() if j != victim and s["comment"] == cancelled["comment"]]
    assert [s["limit_min"] for s in again] == [2 * cancelled["limit_min"]]     # the retry


def test_a_worker_killed_at_its_time_limit_resumes_with_the_same_trials(cluster, tmp_path):
    """One worker with a 1-minute time limit: SLURM ends it (TIMEOUT, SIGTERM) mid-study, the
    retry (10 min) resumes the journal; the complete trials are those of a local run straight
    through (same parameters, same losses), the interrupted trial re-run as the same trial."""
    cfg = calibration_config(trials=20, workers=1)
    straight = workdir(tmp_path / "local", cfg)
    result = snakemake(straight, "--cores", "1", "results/calibration/trials.csv", timeout=1800)
    assert result.returncode == 0, (result.stdout + result.stderr)[-4000:]
    a = trials_of(straight)
    assert list(a["state"]) == ["COMPLETE"] * 20

    work = workdir(tmp_path / "slurm", cfg)
    result = through_slurm(work, "results/calibration/trials.csv", "--set-resources",
                           "calibration_worker:runtime=1 if attempt == 1 else 10")
    out = result.stdout + result.stderr
    assert result.returncode == 0, out[-5000:]
    states = slurm_jobs(submitted(out))
    workers = {j: s for j, s in states.items() if "calibration_worker" in s["comment"]}
    assert sorted((s["state"], s["limit_min"]) for s in workers.values()) == \
        [("COMPLETED", 10), ("TIMEOUT", 1)], workers
    b = trials_of(work)
    assert set(b["state"]) == {"COMPLETE"}
    b = b[b["state"] == "COMPLETE"].reset_index(drop=True)
    cols = trial_columns(a)
    pd.testing.assert_frame_equal(a.loc[:, cols], b.loc[:, cols], check_dtype=False)
    assert not no_temporaries(work)
