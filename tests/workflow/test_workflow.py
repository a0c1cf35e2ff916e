"""The Snakemake workflow: the default plan (dry run) and a real end-to-end run of a tiny config."""

from __future__ import annotations

import re

import pytest
import yaml
from testkit import ROOT
from testkit.workflow import (
    is_png,
    planned_jobs,
    simulate_jobs,
    snakemake,
    tiny_config,
    workdir,
)

import leadercells

# The workflow calls the simulator API (docs/api.md) at parse time (validate_experiments) and in
# every simulate job. Skip only while that API has not landed.
if not callable(getattr(leadercells, "simulate", None)):
    pytest.skip("leadercells.simulate (the simulator API of docs/api.md) is not there yet",
                allow_module_level=True)

from leadercells.measure.morphology import MORPHOLOGY, TESTED
from leadercells.measure.observables import MEASUREMENTS
from leadercells.planning.experiments import expand_experiments, meta_columns


def test_dry_run_plans_every_default_job(tmp_path):
    result = snakemake(workdir(tmp_path), "-n", "--cores", "2")
    assert result.returncode == 0, result.stderr[-3000:]
    jobs = planned_jobs(result.stdout + result.stderr)
    assert jobs["simulate_0_5"] == simulate_jobs(jobs) == 22  # points: 3 substrates, 10 Fmax, 9 Fcable
    for rule in ("summary", "stats", "boxplot"):
        assert jobs[rule] == 3, rule
    for rule in ("table1", "fig1", "fig2", "fig3", "fig4", "sheet_figure", "fig5", "events",
                 "claims", "docs_tables", "all"):
        assert jobs[rule] == 1, rule
    assert jobs["event_map_figure"] == 3  # figs 6-8
    assert jobs["video"] == 3  # videos: video1-video3
    assert not [k for k in jobs if "robustness" in k or k == "simulate_1000_1023"]  # on demand only


def test_dry_run_plans_the_robustness_study(tmp_path):
    """`snakemake robustness`: the three experiments the claims read, copied on seeds 1000-1023
    (one simulate rule for that seed tuple), the events of the substrate runs by the events rule's
    script, their seeding, and the claims on all seeds and on every six-seed set."""
    result = snakemake(workdir(tmp_path), "-n", "--cores", "2", "robustness")
    assert result.returncode == 0, result.stderr[-3000:]
    out = result.stdout + result.stderr
    jobs = planned_jobs(out)
    assert jobs["simulate_1000_1023"] == simulate_jobs(jobs) == 9   # 3 substrates, 3 + 3 levels
    assert jobs["summary"] == 3
    for rule in ("robustness_events", "robustness_seeding", "robustness_claims", "robustness"):
        assert jobs[rule] == 1, rule
    assert "results/robustness/fmax_sweep/runs/33kPa_Fmax-2000_seed1023.nc" in out
    assert "results/robustness/fcable_sweep/runs/33kPa_Fcable-500_seed1000.nc" in out
    assert "results/reproduction/robustness.csv" in out and "stats" not in jobs


def test_dry_run_plans_an_added_experiment_without_code_change(tmp_path):
    extra = tmp_path / "extra.yaml"
    extra.write_text(yaml.safe_dump({"experiments": {"beta_21kPa": {
        "substrate": "21kPa", "seeds": 6, "hours": 16, "record": "snapshots",
        "grid": {"beta": [20, 30, 40]}}}}))
    result = snakemake(workdir(tmp_path), "-n", "--cores", "2", "--configfile", str(extra))
    assert result.returncode == 0, result.stderr[-3000:]
    out = result.stdout + result.stderr
    jobs = planned_jobs(out)
    assert simulate_jobs(jobs) == 22 + 3
    assert jobs["summary"] == jobs["stats"] == jobs["boxplot"] == 4
    for f in ("summary.csv", "stats.csv", "boxplot.png"):
        assert f"results/beta_21kPa/{f}" in out
    assert "results/beta_21kPa/runs/21kPa_beta-30_seed5.nc" in out


def test_a_claim_whose_experiment_is_missing_is_still_planned(tmp_path):
    """Without the fcable_sweep experiment the claims are still decided (claim 6 says why it is
    not testable) instead of the claims target being dropped."""
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    del cfg["experiments"]["fcable_sweep"]
    result = snakemake(workdir(tmp_path, cfg), "-n", "--cores", "2")
    assert result.returncode == 0, result.stderr[-3000:]
    out = result.stdout + result.stderr
    assert planned_jobs(out)["claims"] == 1
    claims = out[out.index("rule claims:"):].split("\n\n", 1)[0]
    assert "results/fmax_sweep/summary.csv" in claims and "fcable_sweep" not in claims


def test_unknown_experiment_key_stops_before_any_job(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"experiments": {"fmax_sweep": {"sedes": 3}}}))
    result = snakemake(workdir(tmp_path), "-n", "--cores", "2", "--configfile", str(bad))
    assert result.returncode != 0
    assert "sedes" in result.stdout + result.stderr
    assert "Job stats" not in result.stdout + result.stderr


def test_bad_grid_level_stops_with_the_key_named(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"experiments": {"fmax_sweep": {"grid": {"Fmax": [1600, "high"]}}}}))
    result = snakemake(workdir(tmp_path), "-n", "--cores", "2", "--configfile", str(bad))
    assert result.returncode != 0
    out = result.stdout + result.stderr
    assert "experiments.fmax_sweep.grid.Fmax" in out and "Job stats" not in out


def test_tiny_workflow_end_to_end(tmp_path):
    """The real workflow (simulator, measurements, statistics, figures) on a tiny config.

    Without the numerics study (tests/studies/numerics/test_numerics.py runs it end to end on the same tiny
    config) and with one of the three videos (the same rule): each job costs seconds."""
    cfg = tiny_config()
    del cfg["numerics"]
    cfg["videos"] = {"video1": cfg["videos"]["video1"]}
    work = workdir(tmp_path, cfg)
    # 300 s: the event analysis, Figs 5-8 and the three videos add 8 jobs (about 190 s in all on
    # a loaded 2-core machine, 170 s was the limit before them)
    result = snakemake(work, "--cores", "2", timeout=900)   # about 5 min on a shared 2-core machine
    log = result.stdout + result.stderr
    assert result.returncode == 0, log[-5000:]

    runs = expand_experiments(cfg)
    assert len(runs) == 6 + 4 + 4
    for run in runs:
        path = work / run.path
        ds = leadercells.core.io.read_dataset(path)
        assert {"x", "y", "vx", "vy", "border", "leader"} <= set(ds.data_vars), run.name
        assert ds.attrs["substrate"] == run.substrate and int(ds.attrs["seed"]) == run.seed
        assert int(ds.attrs["stream"]) == run.stream          # each grid point its own streams
        times = ds["time"].values
        if run.record == "full":
            assert len(times) == round(run.hours / cfg["model"]["record_interval"]) + 1
        else:
            assert times == pytest.approx([0.0, 2.0 - cfg["analysis"]["piv_interval"], 2.0])
        point = run.name.rsplit("_seed", 1)[0]              # one job per grid point
        assert (work / "results" / "benchmarks" / "simulate" / run.experiment
                / f"{point}.tsv").stat().st_size > 0
        assert run.path in (work / "results" / "logs" / "simulate" / run.experiment
                            / f"{point}.log").read_text()

    import pandas as pd

    measured = {"leader_pct_border", "normalised_area", "radial_velocity", "piv_velocity",
                "n_cells"}
    for exp, group in (("substrates", "substrate"), ("fmax_sweep", "Fmax"),
                       ("fcable_sweep", "Fcable")):
        summary = pd.read_csv(work / "results" / exp / "summary.csv")
        exp_runs = [r for r in runs if r.experiment == exp]
        assert list(summary["run"]) == [r.name for r in exp_runs]
        assert set(meta_columns(cfg, exp)) | measured | set(MORPHOLOGY) <= set(summary.columns), exp
        for col in ("facet", "psi6", "off_sheet_pct", "border_spacing", "n_fingers"):
            assert summary[col].notna().all(), (exp, col)
        assert (summary["psi6"].between(0, 1) & summary["off_sheet_pct"].between(0, 100)).all()
        assert summary[group].nunique() == (3 if exp == "substrates" else 2)
        assert summary["n_cells"].min() >= 100, exp
        stats = pd.read_csv(work / "results" / exp / "stats.csv")
        assert {"measurement", "test", "p"} <= set(stats.columns)
        assert set(stats["measurement"]) == set(MEASUREMENTS + TESTED), exp
        assert {"design", "min_detectable"} <= set(stats.columns)
        crn = exp == "fcable_sweep"             # common_random_numbers in the tiny config only
        assert set(stats["design"]) == {"blocked by seed" if crn else "independent"}, exp
        assert (len({r.stream for r in exp_runs}) == 1) == (crn or exp == "substrates"), exp
        ns = stats[stats["p"].notna() & ~stats["significant"].astype(bool)]
        assert ns["min_detectable"].notna().all(), exp
        assert is_png(work / "results" / exp / "boxplot.png")

    figures = work / "results" / "figures"
    for n in (1, 2, 3, 4):
        assert is_png(figures / f"fig{n}.png"), n
        assert (figures / f"fig{n}.pdf").read_bytes()[:5] == b"%PDF-", n
    assert is_png(figures / "sheet_16h.png")   # the README's picture (here at measure_time)
    for n in (5, 6, 7, 8):  # the event figures, "no events" panels where a tiny run has none
        assert is_png(figures / f"fig{n}.png"), n
        assert (figures / f"fig{n}.pdf").read_bytes()[:5] == b"%PDF-", n
    import imageio.v2 as imageio

    n_frames = round(2.5 / cfg["model"]["record_interval"]) + 1
    skipped = round(cfg["analysis"]["piv_interval"] / cfg["model"]["record_interval"])
    for name in cfg["videos"]:
        reader = imageio.get_reader(work / "results" / "videos" / f"{name}.mp4")
        assert reader.count_frames() == n_frames - skipped, name
        assert reader.get_meta_data()["size"] == (640, 560), name
    table1 = pd.read_csv(figures / "table1.csv")
    assert len(table1) >= 1 and len(table1.columns) >= 2

    # The event analyses of the substrate runs (docs/events.md).
    import xarray as xr

    from leadercells.measure.events import (
        DIVISION_COLUMNS,
        EVENT_TABLE_COLUMNS,
        ONSET_COLUMNS,
        PER_RUN_COLUMNS,
        QUANTITY_COLUMNS,
        event_table,
    )

    onsets = pd.read_csv(work / "results" / "events" / "leader_onsets.csv")
    divisions = pd.read_csv(work / "results" / "events" / "divisions.csv")
    assert list(onsets.columns) == ONSET_COLUMNS and list(divisions.columns) == DIVISION_COLUMNS
    assert len(divisions) > 0 and set(divisions["substrate"]) == {"9.4kPa", "21kPa", "33kPa"}
    assert set(onsets["origin"]) <= {"border", "interior"}
    table = pd.read_csv(figures / "events.csv")
    assert list(table.columns) == EVENT_TABLE_COLUMNS
    assert set(table["quantity"]) == set(QUANTITY_COLUMNS) and set(table["controls"]) == {"control", "matched"}
    per_run = pd.read_csv(work / "results" / "events" / "per_run.csv")
    assert list(per_run.columns) == PER_RUN_COLUMNS and per_run["run"].nunique() == 6
    # events.csv is the per-run table's bootstrap (the claims recompute it from per_run.csv)
    ev = cfg["analysis"]["events"]
    again = event_table(per_run, ev["bootstrap"], ev["seed"])
    pd.testing.assert_frame_equal(again, table, check_dtype=False)
    samples = pd.read_csv(work / "results" / "events" / "samples.csv.gz")
    assert set(samples["group"]) == {"event", "control", "matched"}
    regions = pd.read_csv(work / "results" / "events" / "order_regions.csv")
    assert len(regions) == 6 and regions["n_frames"].min() >= 1

    # the claims: both readings, every claim, the CRN sweep (fcable) read with its blocked stats
    from leadercells.claims.verdicts import CLAIM_COLUMNS, EVIDENCE_COLUMNS
    from leadercells.studies.robustness.analysis import SIX_SEED_COLUMNS
    claims = pd.read_csv(work / "results" / "reproduction" / "claims.csv")
    evidence = pd.read_csv(work / "results" / "reproduction" / "evidence.csv", keep_default_na=False,
                           na_values=[""])
    assert list(claims.columns) == CLAIM_COLUMNS + SIX_SEED_COLUMNS
    assert list(claims["claim"]) == list(range(1, 12)) and claims["six_seeds"].isna().all()
    assert list(evidence.columns) == EVIDENCE_COLUMNS
    stats6 = pd.read_csv(work / "results" / "fcable_sweep" / "stats.csv")
    row6 = evidence[(evidence["claim"] == 6) & (evidence["test"] == "anova")]
    if len(row6):
        assert row6["p"].iloc[0] == stats6[(stats6["measurement"] == "leader_pct_border")
                                           & (stats6["test"] == "anova")]["p"].iloc[0]
    assert "## claims" in (work / "results" / "reproduction" / "tables.md").read_text()
    with xr.open_dataset(work / "results" / "events" / "maps.nc") as maps:
        assert maps["order"].dims == ("event", "substrate", "lag", "group", "v", "u")
        assert list(maps["lag"].values) == [-120, -60, -30, -15, 0, 5]
        assert int(maps["n_events"].sel(event="division", lag=5.0, group="event").sum()) > 0
    assert (work / "results" / "benchmarks" / "events" / "events.tsv").stat().st_size > 0

    # No temporary file of an atomic write is left behind.
    assert not [p for p in (work / "results").rglob(".*tmp*")]


def test_truncated_run_file_fails_the_summary_with_one_line_naming_it(tmp_path):
    """A run file cut short (a full disk, a killed copy) stops its experiment's summary with a
    one-line error naming the file, in the job's log and on the terminal, not a netCDF traceback."""
    cfg = tiny_config()
    cfg.pop("numerics")                                   # not needed: a faster parse
    cfg["experiments"] = {"tiny": {"substrate": "33kPa", "seeds": 1, "hours": 2.0,
                                   "record": "snapshots"}}
    work = workdir(tmp_path, cfg)
    (run,) = expand_experiments(cfg)
    ds = leadercells.simulate(run.substrate, run.seed, hours=0.1, config=cfg, record=[0.0, 0.1])
    path = leadercells.core.io.write_dataset(ds, work / run.path)
    whole = path.read_bytes()
    path.write_bytes(whole[: len(whole) // 2])
    result = snakemake(work, "--cores", "1", "results/tiny/summary.csv")
    assert result.returncode != 0
    out = result.stdout + result.stderr
    assert "rule simulate_" not in out                   # the file was given, not re-made
    log = (work / "results" / "logs" / "summary" / "tiny.log").read_text().strip().splitlines()
    assert len(log) == 1 and run.path in log[0] and "truncated" in log[0], log
    assert log[0] in out and "Traceback" not in out
    assert not (work / "results" / "tiny" / "summary.csv").exists()


def _planned_resources(output: str) -> list[tuple[str, dict]]:
    """(rule, resources) of every job printed by a dry run."""
    jobs = []
    for block in re.split(r"\n(?=\[[^\n]*\]\n(?:local)?rule )", output):
        m = re.search(r"^(?:local)?rule (\w+):", block, re.M)
        r = re.search(r"^\s*resources: (.*)$", block, re.M)
        if m and r:
            res = dict(kv.split("=", 1) for kv in r.group(1).split(", "))
            jobs.append((m.group(1), res))
    return jobs


def test_slurm_profile_plans_the_default_run_with_each_rules_resources(tmp_path):
    """`snakemake -n --workflow-profile workflow/profiles/slurm` (docs/cluster.md, "Cluster")."""
    import importlib.util
    if importlib.util.find_spec("snakemake_executor_plugin_slurm") is None:
        pytest.skip("snakemake-executor-plugin-slurm is not installed (pip install -e '.[test]')")
    profile = ROOT / "workflow" / "profiles" / "slurm"
    result = snakemake(workdir(tmp_path), "-n", "--workflow-profile", str(profile))
    out = result.stdout + result.stderr
    assert result.returncode == 0, out[-3000:]
    assert "profiles/slurm" in out
    counts = planned_jobs(out)
    # the same plan as the default executor's, whatever the rules add up to (no stale total)
    local = planned_jobs(snakemake(workdir(tmp_path / "local"), "-n", "--cores", "2").stdout)
    assert counts == local and counts.pop("total") == sum(counts.values())
    # one simulate job per grid point of the default experiments (all its seeds in one process)
    assert counts["simulate_0_5"] == simulate_jobs(counts) == len({
        (r.experiment, r.name.rsplit("_seed", 1)[0]) for r in expand_experiments(yaml.safe_load(
            (ROOT / "config" / "config.yaml").read_text()))})
    assert yaml.safe_load((profile / "config.yaml").read_text())["executor"] == "slurm"
    # the budgets docs/workflow.md derives from the measured costs: (runtime min, mem_mb)
    measured = {"simulate_0_5": (10, 1000), "numerics_pathwise": (10, 1000),
                "numerics_statistical": (10, 1000)}
    jobs = _planned_resources(out)
    assert sorted({rule for rule, _ in jobs}) == sorted(counts)
    assert len(jobs) == sum(counts.values())
    for rule, res in jobs:
        runtime, mem_mb = measured.get(rule, (10, 2000))
        assert (int(res["runtime"]), int(res["mem_mb"])) == (runtime, mem_mb), (rule, res)
