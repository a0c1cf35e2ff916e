"""The numerics study's block (leadercells.studies.numerics.validate_numerics) checked and
planned from the config, the dry run of its rules, and a tiny study end to end."""

from __future__ import annotations

import copy

import pandas as pd
import pytest
from testkit import shipped_config

import leadercells as lc
from leadercells.studies import numerics as nm


def test_plan_of_the_shipped_block():
    cfg = shipped_config()
    plan = nm.validate_numerics(cfg)
    assert plan.dt_fine == pytest.approx(1 / 1200)
    names = [s.name for s in plan.pathwise]
    assert names[:2] == ["exponential_dt1-1200", "exponential_dt1-1200_full_scene"]
    full = dict(plan.full_scene.knobs)
    assert (full["border_interval"], full["density_interval"], full["density_method"]) == \
        (1, 1, "pairs")
    assert len(names) == len(set(names))
    default = [s for s in plan.pathwise if s.scheme == "exponential" and s.label == "default"
               and s.dt == pytest.approx(1 / 60)]
    assert len(default) == 1 and dict(default[0].knobs)["border_interval"] == 5
    fine = plan.ladder_reference
    assert dict(fine.knobs)["border_interval"] == 100     # 5 min at 1/1200 h
    # variants change one knob from the default at the default dt
    variants = {s.label for s in plan.pathwise if s.kind == "shortcut"}
    assert "border_interval=20" in variants and "bending=false" in variants
    assert plan.stat_reference.dt == pytest.approx(1 / 240)
    assert {j.setting.name for j in plan.stat_jobs} == {s.name for s in plan.statistical}
    assert nm.stat_frames(plan, 1 / 60) == pytest.approx([0.0, 16 - 1 / 6, 16.0])


def test_bad_numerics_blocks_name_the_key():
    cfg = shipped_config()
    bad = copy.deepcopy(cfg)
    bad["numerics"]["pathwise"]["window"] = 0.101          # not a whole number of 1/1200 h steps
    with pytest.raises(lc.ConfigError, match="window"):
        nm.validate_numerics(bad)
    bad = copy.deepcopy(cfg)
    bad["numerics"]["pathwise"]["dt"] = [0.001, "1/600"]  # 1/600 not a multiple of 0.001
    with pytest.raises(lc.ConfigError, match="noise grid"):
        nm.validate_numerics(bad)
    bad = copy.deepcopy(cfg)
    bad["numerics"]["statistical"]["substrate"] = "50kPa"
    with pytest.raises(lc.ConfigError, match="50kPa"):
        nm.validate_numerics(bad)
    bad = copy.deepcopy(cfg)
    bad["numerics"]["pathwise"]["shortcuts"] = [{"border_interval": 0}]
    with pytest.raises(lc.ConfigError, match="border_interval"):
        nm.validate_numerics(bad)


def test_dry_run_plans_the_study_from_the_config_block(tmp_path):
    """The study is its own target (snakemake --cores 2 numerics), planned from the config block;
    the default run plans none of it."""
    from testkit.workflow import planned_jobs, snakemake, workdir

    work = workdir(tmp_path)
    result = snakemake(work, "-n", "--cores", "2")
    assert result.returncode == 0, result.stderr[-3000:]
    assert not [r for r in planned_jobs(result.stdout + result.stderr) if r.startswith("numerics")]
    result = snakemake(work, "-n", "--cores", "2", "numerics")
    assert result.returncode == 0, result.stderr[-3000:]
    jobs = planned_jobs(result.stdout + result.stderr)
    plan = nm.study_plan(shipped_config())
    assert jobs["numerics_pathwise"] == len(plan.pathwise_groups()) == 3
    assert jobs["numerics_statistical"] == len(plan.stat_jobs)
    for rule in ("numerics_step_cost", "numerics_table", "numerics_speed_accuracy",
                 "numerics_stability"):
        assert jobs[rule] == 1, rule
    # without the block, no numerics job
    cfg = shipped_config()
    del cfg["numerics"]
    result = snakemake(workdir(tmp_path / "no", cfg), "-n", "--cores", "2", "numerics")
    assert result.returncode == 0, result.stderr[-3000:]
    assert not [r for r in planned_jobs(result.stdout + result.stderr)
                if r.startswith("numerics_")]                # only the empty target itself


def test_tiny_numerics_study_end_to_end(tmp_path):
    """The numerics rules on tests/data/tiny_config.yaml: every output, the table's contract."""
    from testkit.workflow import is_png, snakemake, tiny_config, workdir

    work = workdir(tmp_path, tiny_config())
    targets = ["results/numerics/table.csv", "results/numerics/step_cost.txt",
               "results/figures/speed_accuracy.png", "results/figures/stability.png"]
    result = snakemake(work, "--cores", "2", *targets, timeout=900)  # 35 s quiet; 170 s was hit at load 20
    assert result.returncode == 0, (result.stdout + result.stderr)[-5000:]
    out = work / "results"
    table = pd.read_csv(out / "numerics" / "table.csv")
    for col in ("part", "scheme", "dt", "border_interval", "density_interval", "density_method",
                "neighbour_skin", "bending", "cost_s_per_h", "pathwise_error_um",
                "pathwise_dt_error_um", "stable", "fail_t_h", "growth_factor",
                "stat_error_leader_pct_border", "stat_consistent"):
        assert col in table, col
    assert set(table["part"]) == {"pathwise", "statistical"}
    ref = table[(table["part"] == "pathwise") & (table["setting"] == "exponential_dt1-600")]
    assert (ref["pathwise_dt_error_um"] == 0).all()
    assert not table.loc[table["scheme"] == "euler_maruyama"].query("dt > 0.04")["stable"].any()
    settings = pd.read_csv(out / "numerics" / "settings.csv")
    assert settings["default"].sum() == 1 and settings["pareto"].any()
    stability = pd.read_csv(out / "numerics" / "stability.csv")
    assert {"largest_stable_dt", "bound_dt", "graph_bound_dt"} <= set(stability.columns)
    assert "ms per step" in (out / "numerics" / "step_cost.txt").read_text()
    for fig in ("speed_accuracy", "stability"):
        assert is_png(out / "figures" / f"{fig}.png")
        assert (out / "figures" / f"{fig}.pdf").read_bytes()[:5] == b"%PDF-"
    assert not [p for p in out.rglob(".*tmp*")]
