"""The numerics study (leadercells.studies.numerics): its pure functions on hand-built inputs, the plan
from a config block, and one small real check that the pathwise error falls with dt."""

from __future__ import annotations

import copy

import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import CONFIG

import leadercells as lc
from leadercells.model.noise import coarse_noise
from leadercells.studies import numerics as nm


def config_with_numerics():
    return yaml.safe_load(CONFIG.read_text())


# --- dt values ------------------------------------------------------------------------------------

def test_parse_dt_numbers_and_fractions():
    assert nm.parse_dt("1/60") == pytest.approx(1 / 60)
    assert nm.parse_dt(0.002) == 0.002
    assert nm.parse_dt("1.5/3") == 0.5
    for bad in ("1/0", "eval(1)", "-1/60", True, 0, "1/60/2"):
        with pytest.raises(lc.ConfigError, match="dt"):
            nm.parse_dt(bad)
    assert nm.dt_label(1 / 60) == "1/60" and nm.dt_label(0.003) == "0.003"


def test_refresh_steps_hold_the_physical_interval():
    five_min = 5 / 60
    assert nm.refresh_steps(five_min, 1 / 60) == 5
    assert nm.refresh_steps(five_min, 1 / 1200) == 100
    assert nm.refresh_steps(five_min, 1 / 24) == 2
    assert nm.refresh_steps(five_min, 1 / 6) == 1        # at least one step
    assert nm.refresh_steps(five_min, 1 / 40) == 3       # nearest whole number of steps


# --- errors, fronts, orders -----------------------------------------------------------------------

def test_pathwise_error_of_a_run_against_itself_is_zero_and_positive_when_perturbed():
    rng = np.random.default_rng(0)
    x = rng.normal(size=(50, 2)) * 100
    assert nm.pathwise_error(x, x) == 0.0
    y = x.copy()
    y[3] += [3.0, 4.0]                                   # one cell off by 5 um
    assert nm.pathwise_error(y, x) == pytest.approx(5.0 / np.sqrt(50))
    stats = nm.pathwise_error_stats(y, x, jump=1.0)
    assert stats["median"] == 0.0 and stats["max"] == pytest.approx(5.0) and stats["n_jump"] == 1
    assert np.isnan(nm.pathwise_error(x[:10], x))        # different cells: not comparable
    z = x.copy()
    z[0, 0] = np.nan
    assert np.isnan(nm.pathwise_error(z, x))


def test_pareto_front_of_a_known_point_set():
    cost = [1, 2, 3, 4, 2, 5, np.nan, 1]
    err = [9, 5, 2, 1, 6, 1, 0.1, 9]
    # (2,6) dominated by (2,5); (5,1) by (4,1); the NaN point is never on the front;
    # (1,9) twice: equal points do not dominate each other.
    assert nm.pareto_front(cost, err).tolist() == [True, True, True, True, False, False, False,
                                                   True]


@pytest.mark.parametrize("p", [0.5, 1.0, 2.0])
def test_observed_order_recovers_the_exponent(p):
    dt = np.array([1 / 600, 1 / 300, 1 / 120, 1 / 60, 1 / 24])
    got, c, n = nm.observed_order(dt, 3.0 * dt ** p)
    assert got == pytest.approx(p) and c == pytest.approx(3.0) and n == 5
    noisy = 3.0 * dt ** p * np.exp(np.random.default_rng(1).normal(0, 0.05, dt.size))
    assert nm.observed_order(dt, noisy)[0] == pytest.approx(p, abs=0.1)
    # zeros (the reference itself) and NaN (a failed run) are ignored
    e = 3.0 * dt ** p
    e[0], e[1] = 0.0, np.nan
    assert nm.observed_order(dt, e)[0] == pytest.approx(p)
    assert np.isnan(nm.observed_order(dt[:1], e[:1])[0])


def test_statistical_error_and_its_resolution():
    rng = np.random.default_rng(2)
    ref = rng.normal(10.0, 2.0, 6)
    same = nm.statistical_error(ref, ref)
    assert same["error"] == 0 and same["consistent"]
    assert same["resolution"] == pytest.approx(np.sqrt(2 / 6))   # equal spreads: sqrt(2/n)
    far = nm.statistical_error(ref + 5 * ref.std(ddof=1), ref)
    assert far["error"] == pytest.approx(5.0) and not far["consistent"]
    # Bonferroni: 2.3 standard errors fail a single test (bound 1.96) and pass one of six (2.64)
    shift = 2.3 * ref.std(ddof=1) * np.sqrt(2 / 6)
    assert not nm.statistical_error(ref + shift, ref, 0.05, 1)["consistent"]
    assert nm.statistical_error(ref + shift, ref, 0.05, 6)["consistent"]
    flat = nm.statistical_error([0, 0, 0], [0, 0, 0])
    assert flat["error"] == 0 and flat["consistent"]
    assert nm.statistical_error([1, 1], [0, 0, 0])["error"] == np.inf
    assert nm.statistical_error([1, 3], [2, 2, 2])["error"] == pytest.approx(0.0)
    assert nm.statistical_error([2, 4], [2, 2, 2])["error"] == pytest.approx(1 / 1.0)  # pooled sd 1


def test_amplification_matches_the_linear_bound():
    alpha, beta = 21.3, 50.0
    bound = 2 / (alpha + 2 * beta)
    for scheme in ("euler_maruyama", "heun"):
        assert nm.amplification(scheme, 0.99 * bound, alpha, beta) < 1
        assert nm.amplification(scheme, 1.01 * bound, alpha, beta) > 1
    for dt in (1e-3, 1 / 60, 0.2, 5.0):
        assert nm.amplification("exponential", dt, alpha, beta) < 1
    assert nm.amplification("euler_maruyama", 0.03, alpha, beta) == pytest.approx(
        abs(1 - (alpha + 2 * beta) * 0.03))


def test_velocity_operator_is_the_simulators_split_and_has_the_known_modes():
    p = lc.resolve_params(CONFIG, "33kPa")
    a, b = p.alpha, p.beta
    # two mutual neighbours and a lone cell: modes -alpha (together), -(alpha + 2 beta)
    # (alternating) and -alpha (no neighbours, friction only)
    nb = np.array([[1, -1], [0, -1], [-1, -1]])
    L = nm.velocity_operator(nb, p)
    np.testing.assert_allclose(L, [[-(a + b), b, 0], [b, -(a + b), 0], [0, 0, -a]])
    assert nm.stiffest_rate(p) == pytest.approx(a + 2 * b)
    np.testing.assert_allclose(np.sort(np.linalg.eigvals(L).real), [-(a + 2 * b), -a, -a])
    # on an irregular graph, L v is what the simulator's force split gives: -c v + beta <v_j>
    from leadercells.model import forces
    rng = np.random.default_rng(3)
    nb = np.array([[1, 2, -1], [0, -1, -1], [0, 1, 3], [-1, -1, -1], [3, 2, 0]])
    v = rng.normal(size=(5, 2))
    split = -forces.linear_rate(nb, p)[:, None] * v + b * forces.neighbour_mean_velocity(v, nb)
    np.testing.assert_allclose(nm.velocity_operator(nb, p) @ v, split, rtol=1e-12)


def test_step_cost_scales_the_disc_and_reports_every_part_of_the_loop():
    from leadercells.studies.numerics.cost import scaled, step_cost_report
    p = lc.resolve_params(CONFIG, "33kPa")
    assert scaled(p.n_cells, "33kPa", CONFIG)["diameter"] == pytest.approx(p.diameter)
    assert scaled(4 * p.n_cells, "33kPa", CONFIG, dt=0.01) == {
        "n_cells": 4 * p.n_cells, "diameter": pytest.approx(2 * p.diameter), "dt": 0.01}
    parts = ("neighbours", "density", "border", "forces", "integrator", "division", "recording")
    lines = []
    rows = step_cost_report([60, 120], 3, 2, "33kPa", CONFIG, out=lines.append)
    assert len(lines) == 4 and lines[1].split() == ["N", *parts, "total", "plain", "ratio", "as",
                                                    "written", "ratio"]
    assert lines[3].split()[0] == "120"
    for row, n, line in zip(rows, (60, 120), lines[2:]):
        assert row["n"] == n and tuple(row)[1:] == (*parts, "total", "reference_plain",
                                                    "reference_as_written")
        assert 0 < sum(row[k] for k in parts) <= 1.05 * row["total"]   # the parts add up
        cols = line.split()
        # the printed ratios are the reference's total over the step's
        assert float(cols[-3]) == pytest.approx(row["reference_plain"] / row["total"], abs=0.06)
        assert float(cols[-1]) == pytest.approx(row["reference_as_written"] / row["total"], abs=0.06)


def test_growth_factor_and_stability_summary_on_fake_failure_traces():
    t = np.arange(1, 9) * 0.02
    v = 50.0 * 1.5 ** np.arange(8)
    trace = np.c_[t, v]
    assert nm.growth_factor(trace) == pytest.approx(1.5)
    trace_nan = np.r_[trace, [[0.18, np.nan]]]            # the failing step may be NaN
    assert nm.growth_factor(trace_nan) == pytest.approx(1.5)
    assert np.isnan(nm.growth_factor(trace[:1]))

    class Fake(lc.NumericalInstability):
        pass

    err = Fake("step 9 (t = 0.18 h) ...; Try dt", step=9, t=0.18, dt=0.02, max_displacement=9.0,
               suggested_dt=0.015, speed_trace=trace_nan)
    info = nm.failure_info(err)
    assert info["stable"] is False and info["fail_t_h"] == 0.18 and info["fail_step"] == 9
    assert info["growth_factor"] == pytest.approx(1.5)

    rows = []
    for sub, fail_above in (("9.4kPa", 0.02), ("33kPa", 0.01)):
        for dt in (0.005, 0.01, 0.02, 0.05):
            stable = dt <= fail_above
            rows.append({"part": "pathwise", "kind": "dt", "scheme": "euler_maruyama",
                         "substrate": sub, "dt": dt, "stable": stable, "bound_dt": 0.0165,
                         "predicted_growth": 2.0, "fail_t_h": np.nan if stable else 10 * dt,
                         "fail_step": np.nan if stable else 10,
                         "growth_factor": np.nan if stable else 1.4})
    rows.append({**rows[0], "kind": "shortcut", "stable": False})   # not a ladder run: ignored
    s = nm.stability_summary(pd.DataFrame(rows)).set_index("substrate")
    assert s.loc["9.4kPa", "largest_stable_dt"] == 0.02
    assert s.loc["9.4kPa", "smallest_failing_dt"] == 0.05
    assert s.loc["33kPa", "largest_stable_dt"] == 0.01
    assert s.loc["33kPa", "smallest_failing_dt"] == 0.02
    assert s.loc["33kPa", "fail_t_h"] == pytest.approx(0.2)
    assert s.loc["33kPa", "n_failed"] == 2
    assert s.loc["33kPa", "stable_to_bound"] == pytest.approx(0.01 / 0.0165)


# --- the plan from a config block -----------------------------------------------------------------

def test_plan_of_the_shipped_block():
    cfg = config_with_numerics()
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
    cfg = config_with_numerics()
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


# --- tables from hand-built job rows --------------------------------------------------------------

def test_build_tables_marks_front_default_and_statistical_errors():
    cfg = config_with_numerics()
    plan = nm.study_plan(cfg)
    pw_rows, st_rows = [], []
    for s in plan.pathwise:
        err = 0.0 if s.kind == "full_scene" else 0.1 + s.dt * 10
        stable = not (s.scheme != "exponential" and s.dt > 0.02)
        pw_rows.append({"part": "pathwise", "substrate": "33kPa", "seed": 0, "setting": s.name,
                        "kind": s.kind, "shortcut": s.label, "scheme": s.scheme, "dt": s.dt,
                        "dt_label": nm.dt_label(s.dt), **dict(s.knobs), "stable": stable,
                        "bound_dt": 0.0165, "predicted_growth": 1.0,
                        "cost_s_per_h": (1 / s.dt) / 300 if stable else np.nan,
                        "pathwise_error_um": err if stable else np.nan,
                        "pathwise_dt_error_um": err, "pathwise_dt_median_um": err / 2,
                        "velocity_dt_error_um_h": err})
    rng = np.random.default_rng(3)
    for s in plan.statistical:
        for seed in plan.stat_seeds:
            st_rows.append({"part": "statistical", "substrate": "33kPa", "seed": seed,
                            "setting": s.name, "kind": s.kind, "shortcut": s.label,
                            "scheme": s.scheme, "dt": s.dt, "dt_label": nm.dt_label(s.dt),
                            **dict(s.knobs), "stable": True, "cost_s_per_h": 1 / s.dt / 300,
                            **{m: rng.normal(5, 1) for m in plan.measurements}})
    out = nm.build_tables([pd.DataFrame(pw_rows)], [pd.DataFrame(st_rows)], plan)
    settings = out["settings"]
    assert settings["default"].sum() == 1
    ref = settings[settings["setting"] == plan.stat_reference.name]
    assert ref["stat_error_max"].iloc[0] == 0 and ref["reference"].iloc[0] == "stat_reference"
    assert settings["pareto"].any()
    assert not settings.loc[settings["kind"] == "full_scene", "pareto"].any()
    front = settings[settings["pareto"]]
    for _, r in front.iterrows():                       # nothing on the front is dominated
        better = settings[(settings["cost_s_per_h"] <= r["cost_s_per_h"])
                          & (settings["pathwise_error_um"] < r["pathwise_error_um"])
                          & (settings["kind"] != "full_scene")]
        assert better.empty
    orders = out["orders"].set_index(["scheme", "substrate"])
    assert orders.loc[("exponential", "all"), "points"] >= 3
    assert set(out["table"]["part"]) == {"pathwise", "statistical"}


# --- one small real check -------------------------------------------------------------------------

def test_exponential_pathwise_error_falls_with_dt_on_a_shared_noise_path():
    """A tiny monolayer (60 cells), division off, one noise path on the 1/1200 h grid, 0.25 h."""
    over = {"n_cells": 60, "diameter": 136.0, "T0": 1e12, "border_interval": 1,
            "density_interval": 1}
    window, fine = 0.25, 1 / 1200
    base = lc.resolve_params(CONFIG, "33kPa", over)
    xi = np.random.default_rng(7).standard_normal((round(window / fine), base.n_cells, 2))
    ends = {}
    for k in (1200, 240, 60):
        m = 1200 // k
        p = lc.resolve_params(CONFIG, "33kPa", {**over, "dt": 1 / k, "record_interval": window})
        ds = lc.simulate("33kPa", 0, hours=window, params=p, record=[0.0, window],
                         noise_xi=xi if m == 1 else coarse_noise(xi, m, fine, p.tau))
        ends[k] = np.c_[ds.x.values[-1], ds.y.values[-1]].astype(float)
    e240 = nm.pathwise_error(ends[240], ends[1200])
    e60 = nm.pathwise_error(ends[60], ends[1200])
    assert 0 < e240 < e60
    assert nm.pathwise_error(ends[1200], ends[1200]) == 0


# --- the workflow's numerics rules ----------------------------------------------------------------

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
    plan = nm.study_plan(config_with_numerics())
    assert jobs["numerics_pathwise"] == len(plan.pathwise_groups()) == 3
    assert jobs["numerics_statistical"] == len(plan.stat_jobs)
    for rule in ("numerics_step_cost", "numerics_table", "numerics_speed_accuracy",
                 "numerics_stability"):
        assert jobs[rule] == 1, rule
    # without the block, no numerics job
    cfg = config_with_numerics()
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
    result = snakemake(work, "--cores", "2", *targets, timeout=170)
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


def test_numerics_figure_labels_and_significance_are_arguments_not_module_state():
    """The figures read the durations from their table and the band from `significance` (the
    config's numerics.statistical.significance); nothing is left in module globals."""
    from scipy.stats import norm

    from leadercells.figures import numerics as nf

    table = pd.DataFrame({"part": ["pathwise", "statistical"], "hours": [1.0, 16.0]})
    assert nf._durations(table) == nf.Labels("1 h", "16 h")
    assert nf._durations(None) == nf.Labels()
    s = pd.DataFrame(columns=["stat_error_a", "stat_error_b", "stat_error_max"])
    assert nf._zcrit(s, 0.05) == pytest.approx(norm.ppf(1 - 0.05 / 4))
    assert nf._zcrit(s, 0.01) == pytest.approx(norm.ppf(1 - 0.01 / 4))
    assert not any(name in vars(nf) for name in ("_WINDOW", "_HOURS"))
