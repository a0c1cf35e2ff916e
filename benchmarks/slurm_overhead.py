"""What SLURM adds to the workflow: submission overhead per job, and the tiny workflow's wall time
through the SLURM executor against a local `--cores 2` run (docs/cluster.md, "Cluster").

    tools/slurm-local.sh start
    python benchmarks/slurm_overhead.py [--empty 10] [--skip-workflow]
    tools/slurm-local.sh stop

Printed, all from one run:
1. empty jobs (`sbatch --wrap true`, `--empty` of them, one after the other): the sbatch call's
   own time and the submission-to-end time SLURM records (1 s resolution), medians;
2. the tiny workflow of tests/workflow/test_workflow.py (test_tiny_workflow_end_to_end's config), first
   locally (`--cores 2`), then through SLURM with workflow/profiles/slurm (and the site profile
   LEADERCELLS_SLURM_PROFILE, default workflow/profiles/slurm-local): both wall times and their
   ratio; per job, SLURM's elapsed time (start to end of the batch job), the job's own work
   (its benchmark: file, where the rule has one) and the difference (the job step's Snakemake
   start-up and srun), and the queue wait (submission to start), medians and maxima;
3. the profile's resources against the jobs' measured use: per rule the largest benchmark
   wall time and max RSS beside the profile's runtime and mem_mb.
The machine's other load is printed with the figures (the load average before each part).
"""

from __future__ import annotations

import argparse
import datetime as dt
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from test_cluster import PROFILE, SITE, compared_files, submitted, through_slurm, workflow_config  # noqa: E402
from test_workflow import snakemake, workdir  # noqa: E402


def load() -> str:
    return " ".join(Path("/proc/loadavg").read_text().split()[:3])


def squeue_times(ids) -> dict[str, dict]:
    """Submission, start and end of jobs `ids` (squeue keeps them MinJobAge seconds), datetimes."""
    out = subprocess.run(["squeue", "--states=all", "-h", "-o", "%i|%T|%V|%S|%e|%k", "-j",
                          ",".join(ids)], capture_output=True, text=True, check=True).stdout
    jobs = {}
    for line in out.splitlines():
        jid, state, sub, start, end, comment = line.split("|")
        jobs[jid] = dict(state=state, comment=comment,
                         **{k: None if v in ("N/A", "NONE", "Unknown") else dt.datetime.fromisoformat(v)
                            for k, v in (("submit", sub), ("start", start), ("end", end))})
    return jobs


def empty_jobs(n: int) -> None:
    calls, latency = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(n):
            t0 = time.perf_counter()
            jid = subprocess.run(["sbatch", "--parsable", "-o", f"{tmp}/%j.out", "--wrap", "true"],
                                 capture_output=True, text=True, check=True).stdout.strip()
            calls.append(time.perf_counter() - t0)
            while True:
                j = squeue_times([jid])[jid]
                if j["state"] not in ("PENDING", "RUNNING", "CONFIGURING", "COMPLETING"):
                    break
                time.sleep(0.2)
            latency.append((j["end"] - j["submit"]).total_seconds())
    print(f"empty jobs (sbatch --wrap true) x {n}: sbatch call median "
          f"{statistics.median(calls) * 1000:.0f} ms (max {max(calls) * 1000:.0f}), submission "
          f"to end median {statistics.median(latency):.0f} s (max {max(latency):.0f}; 1 s "
          "resolution)")


def benchmark_seconds(work: Path) -> dict[str, tuple[float, float]]:
    """benchmark file (relative to results/benchmarks) -> (s, max_rss MB) of its last line."""
    out = {}
    for f in (work / "results" / "benchmarks").rglob("*.tsv"):
        row = pd.read_csv(f, sep="\t").iloc[-1]
        rss = float(row["max_rss"]) if str(row["max_rss"]) not in ("-", "nan") else float("nan")
        out[str(f.relative_to(work / "results" / "benchmarks"))] = (float(row["s"]), rss)
    return out


def profile_resources() -> tuple[dict, dict]:
    prof = yaml.safe_load((PROFILE / "config.yaml").read_text())
    return prof["default-resources"], prof.get("set-resources", {})


def workflow() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        cfg = workflow_config()
        local = workdir(Path(tmp) / "local", cfg)
        print(f"load before the local run: {load()}")
        t0 = time.perf_counter()
        r = snakemake(local, "--cores", "2", timeout=3600)
        t_local = time.perf_counter() - t0
        assert r.returncode == 0, (r.stdout + r.stderr)[-3000:]

        work = workdir(Path(tmp) / "slurm", cfg)
        print(f"load before the SLURM run: {load()}")
        t0 = time.perf_counter()
        r = through_slurm(work, timeout=3600)
        t_slurm = time.perf_counter() - t0
        log = r.stdout + r.stderr
        assert r.returncode == 0, log[-3000:]
        ids = submitted(log)
        jobs = squeue_times(ids)
        same = sum((work / p).read_bytes() == (local / p).read_bytes()
                   for p in compared_files(local))
        print(f"tiny workflow: local --cores 2 {t_local:.0f} s, through SLURM {t_slurm:.0f} s "
              f"(x {t_slurm / t_local:.2f}); {len(ids)} jobs submitted with sbatch, states "
              f"{sorted(set(j['state'] for j in jobs.values()))}; {same} of "
              f"{len(compared_files(local))} compared files identical to the local run's")

        bench = benchmark_seconds(work)
        rows = []
        for j in jobs.values():
            m = re.match(r"rule_(\w+?)(?:_wildcards_(.*))?$", j["comment"])
            rule, wc = m.group(1), m.group(2) or ""
            elapsed = (j["end"] - j["start"]).total_seconds()
            wait = (j["start"] - j["submit"]).total_seconds()
            own = [s for f, (s, _) in bench.items()
                   if wc and f.replace("/", "_").removesuffix(".tsv").endswith(wc)
                   or not wc and Path(f).stem == rule]
            rows.append(dict(rule=rule, elapsed=elapsed, wait=wait,
                             own=own[0] if len(own) == 1 else float("nan")))
        t = pd.DataFrame(rows)
        t["overhead"] = t["elapsed"] - t["own"]
        withb = t.dropna(subset=["own"])
        print(f"per job ({len(t)}): SLURM elapsed median {t['elapsed'].median():.0f} s (max "
              f"{t['elapsed'].max():.0f}); queue wait median {t['wait'].median():.0f} s (max "
              f"{t['wait'].max():.0f}; 2 cores, at most 2 jobs at once)")
        print(f"jobs with a benchmark file ({len(withb)}): own work median "
              f"{withb['own'].median():.1f} s, SLURM elapsed minus own work median "
              f"{withb['overhead'].median():.1f} s (max {withb['overhead'].max():.1f})")

        default, per_rule = profile_resources()
        print("profile against measured use (benchmark files of the SLURM run):")
        print(f"  {'benchmark':44s} {'s':>7s} {'max_rss MB':>10s}  profile runtime, mem_mb")
        for f, (s, rss) in sorted(bench.items()):
            rule = "simulate_0_1" if f.startswith("simulate/") else Path(f).parent.name
            res = {**default, **per_rule.get(rule, {})}
            print(f"  {f:44s} {s:7.1f} {rss:10.0f}  {res['runtime']} min, {res['mem_mb']} MB")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--empty", type=int, default=10, help="empty jobs to time (default 10)")
    ap.add_argument("--skip-workflow", action="store_true", help="only the empty jobs")
    args = ap.parse_args()
    print(f"profiles: {PROFILE} + {SITE}; load {load()}; {os.cpu_count()} cores")
    empty_jobs(args.empty)
    if not args.skip_workflow:
        workflow()


if __name__ == "__main__":
    main()
