"""The robustness study: its experiments derived from the default blocks, its seeds held out and
checked, the share of six-seed sets on tables whose answer is known, which verdicts more seeds
would settle, and the columns the default claims table takes from it."""

import copy
import math

import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import CONFIG

from leadercells import ConfigError, stats
from leadercells.claims import verdicts as C
from leadercells.measure.seeding_stats import seeding_runs, table1, table1_from_seeding
from leadercells.planning.experiments import experiment_runs, stats_block
from leadercells.planning.seeds import study_seeds, validate_seed_ranges
from leadercells.studies.robustness import analysis as R
from leadercells.studies.robustness import settling
from leadercells.studies.robustness.study import (
    grid_subset,
    robustness_blocks,
    robustness_experiments,
    study_notes,
    validate_robustness,
)


@pytest.fixture
def config():
    return yaml.safe_load(CONFIG.read_text())


# --------------------------------------------------------------------------------------------
# The study's experiments and seeds


def test_blocks_are_the_default_experiments_with_the_studys_seeds_and_the_sweeps_ends_and_middle(config):
    config["experiments"]["fmax_sweep"]["set"]["T0"] = 30.0           # a setting added later
    config["experiments"]["substrates"]["set"] = {"integrator": "heun"}
    config["experiments"]["fcable_sweep"]["common_random_numbers"] = True
    blocks = robustness_blocks(config)
    assert list(blocks) == robustness_experiments(config) == [
        "robustness/substrates", "robustness/fmax_sweep", "robustness/fcable_sweep",
        "robustness_calibrated/substrates", "robustness_calibrated/fmax_sweep",
        "robustness_calibrated/fcable_sweep"]                  # robustness.overlays.calibrated
    fmax = blocks["robustness/fmax_sweep"]
    assert fmax["set"] == {**config["experiments"]["fmax_sweep"]["set"]}   # carried over
    assert fmax["set"]["T0"] == 30.0 and fmax["set"]["dt"] == "1/24"
    assert fmax["grid"] == {"Fmax": [1600.0, 2000.0, 2500.0]}
    assert blocks["robustness/fcable_sweep"]["grid"] == {"Fcable": [100.0, 500.0, 900.0]}
    assert blocks["robustness/substrates"]["set"] == {"integrator": "heun"}
    for name, b in blocks.items():
        if not name.startswith("robustness/"):
            continue                                # the overlay's copies: their own test below
        base = config["experiments"][name.split("/")[1]]
        assert {k: v for k, v in b.items() if k not in ("seeds", "first_seed", "grid")} == \
            {k: v for k, v in base.items() if k not in ("seeds", "grid")}, name
    runs = experiment_runs(config, "robustness/fmax_sweep")
    assert len(runs) == 3 * 24 and {r.seed for r in runs} == set(range(1000, 1024))
    assert all(r.overrides["T0"] == 30.0 and r.overrides["dt"] == "1/24" for r in runs)
    assert runs[0].path == "results/robustness/fmax_sweep/runs/33kPa_Fmax-1600_seed1000.nc"
    sub = experiment_runs(config, "robustness/substrates")
    assert {r.record for r in sub} == {"full"} and {r.hours for r in sub} == {20.0}
    assert stats_block(config, "robustness/fcable_sweep") == "seed"
    # the default experiments' seeds and the study's do not meet
    assert not {r.seed for r in experiment_runs(config, "fmax_sweep")} & {r.seed for r in runs}
    notes = study_notes(config)
    assert notes[5] == "Fmax at 1600, 2000, 2500 (3 of the 10 levels of experiments.fmax_sweep)"
    del config["robustness"]
    assert robustness_blocks(config) == {}


def test_grid_subset_keeps_the_ends_and_spaces_the_rest_by_index():
    assert grid_subset(list(range(10)), 3) == [0, 4, 9]
    assert grid_subset(list(range(9)), 3) == [0, 4, 8]
    assert grid_subset(list(range(9)), 2) == [0, 8]
    assert grid_subset(list(range(10)), 4) == [0, 3, 6, 9]
    assert grid_subset([1, 2], 3) == [1, 2]


def test_the_studys_seeds_come_from_its_verdict_range_and_are_checked(config):
    validate_seed_ranges(config)
    assert list(study_seeds(config, "robustness")) == list(range(1000, 1024))
    bad = copy.deepcopy(config)
    bad["robustness"]["first_seed"] = 500                       # the claims table's range
    with pytest.raises(ConfigError, match=r"robustness\.first_seed: seeds 500-523 leave its verdict "
                                          r"range seed_ranges\.verdict\.robustness \(1000-9999\)"):
        validate_seed_ranges(bad)
    bad = copy.deepcopy(config)
    bad["robustness"]["first_seed"] = 9990                      # runs past its end
    with pytest.raises(ConfigError, match=r"robustness\.first_seed: seeds 9990-10013 leave"):
        validate_seed_ranges(bad)
    bad = copy.deepcopy(config)
    del bad["seed_ranges"]["verdict"]["robustness"]
    with pytest.raises(ConfigError, match=r"seed_ranges\.verdict\.robustness: missing"):
        validate_seed_ranges(bad)
    bad = copy.deepcopy(config)                                 # a search may not draw here
    bad["seed_ranges"]["search"] = {"first": 1010, "last": 1020}
    with pytest.raises(ConfigError, match=r"overlap the verdict range seed_ranges\.verdict\.robustness"):
        validate_seed_ranges(bad)


def test_a_bad_robustness_block_is_refused_naming_the_key(config):
    validate_robustness(config)
    for edit, key in (({"sets": 3}, r"robustness\.sets: unknown key"),
                      ({"set_size": 30}, r"robustness\.set_size: 30 seeds per set"),
                      ({"resampled_sets": -1}, r"robustness\.resampled_sets: expected an integer >= 0"),
                      ({"seeds": True}, r"robustness\.seeds: expected an integer >= 2")):
        bad = copy.deepcopy(config)
        bad["robustness"].update(edit)
        with pytest.raises(ConfigError, match=key):
            validate_robustness(bad)


# --------------------------------------------------------------------------------------------
# The sets and their shares


def test_seed_sets_disjoint_then_resampled_without_replacement_and_reproducible():
    sets = R.seed_sets(range(1000, 1024), 6, 50, rng_seed=3)
    disjoint = [s for k, _, s in sets if k == R.DISJOINT]
    assert disjoint == [tuple(range(1000 + 6 * i, 1006 + 6 * i)) for i in range(4)]
    drawn = [s for k, _, s in sets if k == R.RESAMPLED]
    assert len(drawn) == 50 and all(len(set(s)) == 6 and list(s) == sorted(s) for s in drawn)
    assert all(set(s) <= set(range(1000, 1024)) for s in drawn)
    assert R.seed_sets(range(1000, 1024), 6, 50, rng_seed=3) == sets
    assert R.seed_sets(range(1000, 1024), 6, 50, rng_seed=4)[4:] != sets[4:]
    assert len({s for s in drawn}) > 45                  # 134 596 possible sets: few repeats
    with pytest.raises(ValueError):
        R.seed_sets(range(4), 6, 1)


def _cells(seeds, outlier):
    """A substrates table where 21 kPa has the most cells in every run but one: seed `outlier`,
    whose 21 kPa run has so few that the 21 kPa mean of any set holding it is the lowest."""
    rng = np.random.default_rng(0)
    rows = []
    for s in seeds:
        for sub, m in (("9.4kPa", 500.0), ("21kPa", 600.0), ("33kPa", 550.0)):
            v = -5000.0 if (sub == "21kPa" and s == outlier) else m + 5 * rng.standard_normal()
            rows.append({"substrate": sub, "seed": s, "run": f"{sub}_seed{s}", "n_cells": v})
    return pd.DataFrame(rows)


def test_share_of_six_seed_sets_on_a_claim_that_holds_in_exactly_half_of_them():
    """Claim 4 as worded (21 kPa has the highest mean cell count) holds in a set exactly when the
    set leaves out seed 100: in one of the two disjoint sets, and in half of all six-seed sets of
    the twelve (each seed is in 6 of 12 places); the resampled share counts the drawn sets."""
    seeds = list(range(100, 112))
    inp = C.ClaimInputs(substrates=_cells(seeds, outlier=100))
    sets = R.seed_sets(seeds, 6, 60, rng_seed=0)
    table = R.set_verdicts(inp, sets, claims=[4])
    assert len(table) == len(sets) and set(table["claim"]) == {4}
    got = dict(zip(table["seeds"], table["verdict"]))
    for _, _, s in sets:                                       # the known answer, set by set
        assert got[" ".join(map(str, s))] == (C.NOT if 100 in s else C.REPRODUCED)
    sh = R.shares(table)
    assert R.share_of(sh, 4, "worded", C.REPRODUCED, kind=R.DISJOINT) == 0.5
    assert R.share_of(sh, 4, "worded", C.NOT, kind=R.DISJOINT) == 0.5
    without = sum(100 not in s for k, _, s in sets if k == R.RESAMPLED) / 60
    assert R.share_of(sh, 4, "worded", C.REPRODUCED) == pytest.approx(without)
    assert abs(without - 0.5) < 4 * math.sqrt(0.25 / 60)       # draws without replacement
    assert R.share_of(sh, 4, "worded", C.PARTLY) == 0.0
    total = sh[(sh["claim"] == 4) & (sh["kind"] == R.RESAMPLED) & (sh["reading"] == "worded")]
    assert total["share"].sum() == pytest.approx(1.0) and set(total["sets"]) == {60}
    # the same with two worker processes
    pd.testing.assert_frame_equal(R.set_verdicts(inp, sets[:8], claims=[4], processes=2),
                                  table.iloc[:8])


def _seeded_run(substrate, seed, jitter):
    from testkit.runs import synthetic_run

    ds = synthetic_run(substrate, seed=seed)
    rng = np.random.default_rng(seed)
    for v in ("x", "y"):
        ds[v].values[0] += (jitter * rng.standard_normal(ds[v].shape[1])).astype(np.float32)
    return ds


def test_table1_of_any_subset_of_runs_comes_from_the_per_run_seeding_table():
    runs = [_seeded_run(s, k, 1.5) for s in ("21kPa", "33kPa") for k in range(3)]
    seeding = seeding_runs(runs)
    assert list(seeding["seed"]) == [0, 1, 2, 0, 1, 2]
    pd.testing.assert_frame_equal(table1_from_seeding(seeding), table1(runs), check_exact=False,
                                  rtol=1e-12)
    part = table1_from_seeding(seeding[seeding["seed"].isin([0, 2])])
    direct = table1([r for r in runs if int(r.attrs["seed"]) in (0, 2)])
    pd.testing.assert_frame_equal(part, direct, check_exact=False, rtol=1e-12)
    assert part["n_seeds"].tolist() == [2, 2]
    assert part["distance_sd_um"].iloc[0] != table1(runs)["distance_sd_um"].iloc[0]


# --------------------------------------------------------------------------------------------
# Settled or not, and the seeds that would settle it


def _ev(claim, part, reading, holds, **kw):
    return C._part(claim, part, reading, "test", holds, **kw)


def test_settling_on_hand_built_evidence():
    rows = [
        # claim 1: a pair established, a pair not significant, the similar pair powered
        _ev(1, "top", C.STRICT, False), _ev(1, "top:21kPa>9.4kPa", C.REPORTED, True, estimate=3.0, p=0.001),
        _ev(1, "top:21kPa>33kPa", C.REPORTED, False, estimate=1.0, ci_low=-0.5, ci_high=2.5, p=0.3,
            min_detectable=2.0),
        _ev(1, "similar", C.STRICT, True, estimate=0.2, p=0.8, min_detectable=0.9, reference=1.0),
        _ev(1, "similar", C.WORDED, True, estimate=0.2, p=0.8),          # not a deciding row
        # claim 2: the similar pair not powered; claim 6: an ANOVA that rejects
        _ev(2, "similar", C.STRICT, False, estimate=0.2, p=0.8, min_detectable=3.0, reference=1.0),
        _ev(6, "no_change", C.STRICT, False, p=1e-4, reference=2.0),
        # claim 10: an interval below 0 (shown otherwise), one across 0; claim 9 "before" < 0
        _ev(10, "rises", C.STRICT, False, substrate="21kPa", estimate=-0.07, ci_low=-0.1, ci_high=-0.04),
        _ev(10, "rises", C.STRICT, False, substrate="33kPa", estimate=0.02, ci_low=-0.01, ci_high=0.05),
        _ev(9, "before", C.STRICT, False, substrate="33kPa", estimate=-0.01, ci_low=-0.03, ci_high=0.01),
        _ev(11, "table1", C.STRICT, True, substrate="9.4kPa", estimate=0.03, reference=0.1),
        _ev(8, "ordered", C.STRICT, None, substrate="9.4kPa"),
    ]
    st = settling.settling(pd.DataFrame(rows, columns=C.EVIDENCE_COLUMNS), n_seeds=24)
    by = {(r.claim, r.part, r.substrate): r for r in st.itertuples()}
    assert len(st) == 10                                   # the head and the worded row left out
    assert by[(1, "top:21kPa>9.4kPa", "")].outcome == "holds"
    open_pair = by[(1, "top:21kPa>33kPa", "")]
    assert not open_pair.settled and open_pair.seeds_needed == math.ceil(24 * (2.0 / 1.0) ** 2)
    assert by[(1, "similar", "")].outcome == "powered"
    assert by[(2, "similar", "")].seeds_needed == 24 * 9          # detectable 3 against 1
    assert by[(6, "no_change", "")].outcome == "differs"
    assert by[(10, "rises", "21kPa")].outcome == "shown otherwise"
    wide = by[(10, "rises", "33kPa")]
    md = stats.detectable_from_interval(-0.01, 0.05)
    assert not wide.settled and wide.detectable == pytest.approx(md)
    assert wide.seeds_needed == math.ceil(24 * (md / 0.02) ** 2)
    assert not by[(9, "before", "33kPa")].settled             # across 0: not shown otherwise
    assert by[(11, "table1", "9.4kPa")].kind == "no test"
    assert by[(8, "ordered", "9.4kPa")].kind == "not testable"
    summary = settling.claim_settling(st[st["claim"] == 1])
    assert summary["settled"] == "no" and summary["seeds_needed"] == 96
    assert summary["unsettled"] == "top:21kPa>33kPa: 96"
    assert settling.claim_settling(st[st["claim"] == 6])["settled"] == "yes"
    assert settling.claim_settling(st[st["claim"] == 11])["settled"] == "no test"


def test_seeds_to_detect_scales_with_the_square_of_the_ratio():
    assert stats.seeds_to_detect(24, 2.0, 1.0) == 96
    assert stats.seeds_to_detect(24, 1.0, 2.0) == 6
    assert stats.seeds_to_detect(24, 1.0, 0.0) == math.inf
    assert math.isnan(stats.seeds_to_detect(24, float("nan"), 1.0))
    # the exact detectable difference of a Bonferroni t-test at those seeds: the scaling errs on
    # the safe side (the t quantiles fall with n), by less than 3 %
    d24 = stats.detectable_ttest(24, 24, 1.0, 0.05 / 3)
    n = stats.seeds_to_detect(24, d24, d24 / 2)
    assert 0.97 * d24 / 2 < stats.detectable_ttest(n, n, 1.0, 0.05 / 3) <= d24 / 2


# --------------------------------------------------------------------------------------------
# The table and the claims table's columns


def test_the_table_and_the_claims_tables_columns():
    seeds = list(range(100, 112))
    inp = C.ClaimInputs(substrates=_cells(seeds, outlier=100))
    out = R.run_study(inp, seeds, set_size=6, resampled=20, commit="abc1234",
                      notes={4: "a note"})
    rob = out["robustness"]
    assert list(rob.columns) == R.ROBUSTNESS_COLUMNS and list(rob["claim"]) == list(range(1, 12))
    r4 = rob.set_index("claim").loc[4]
    assert r4["verdict"] == C.NOT                   # on all 12 seeds the outlier drags 21 kPa down
    assert r4["disjoint"] == "1/2" and r4["seeds"] == "100-111" and r4["commit"] == "abc1234"
    assert r4["share"] == r4["share_worded_not_reproduced"]
    assert r4["share_worded_reproduced"] + r4["share_worded_not_reproduced"] == pytest.approx(1.0)
    assert r4["note"] == "a note" and r4["sets_resampled"] == 20 and r4["sets_disjoint"] == 2
    assert "top:21kPa>9.4kPa" in r4["effects"]
    assert rob.set_index("claim").loc[1, "settled"] == "not testable"     # no leader % column
    # the default table (its own verdicts) takes the share of ITS verdict
    assert 0 < r4["share_worded_reproduced"] < 1
    for verdict in (C.REPRODUCED, C.PARTLY):
        default = out["claims"].assign(verdict=lambda t: np.where(t["claim"] == 4, verdict,
                                                                    t["verdict"]))
        with_six = R.six_seed_columns(default, rob)
        assert list(with_six.columns) == C.CLAIM_COLUMNS + R.SIX_SEED_COLUMNS
        row = with_six.set_index("claim").loc[4]
        assert row["six_seeds"] == r4[f"share_worded_{verdict.replace(' ', '_')}"]
    assert row["six_seeds"] == 0.0 and row["six_seeds_strict"] == r4["share_strict"]
    assert row["robustness_run"] == "commit abc1234, seeds 100-111, 20 resampled sets of 6"
    # through the file, as the workflow hands it over
    none = R.six_seed_columns(default, None)
    assert none["six_seeds"].isna().all() and "no robustness run" in none["robustness_run"].iloc[0]


def test_last_robustness_reads_the_file_the_claims_rule_is_given(tmp_path):
    assert R.last_robustness(tmp_path / "robustness.csv") is None
    seeds = list(range(100, 112))
    rob = R.run_study(C.ClaimInputs(substrates=_cells(seeds, 100)), seeds, resampled=4)["robustness"]
    rob.to_csv(tmp_path / "robustness.csv", index=False)
    recs = R.last_robustness(tmp_path / "robustness.csv")
    assert len(recs) == 11 and set(recs[0]) == set(R.LAST_RUN_COLUMNS)
    table = C.evaluate(C.ClaimInputs(substrates=_cells(seeds, 100))).table
    pd.testing.assert_frame_equal(R.six_seed_columns(table, pd.DataFrame(recs)),
                                  R.six_seed_columns(table, rob), check_dtype=False)
    pd.DataFrame({"claim": [1]}).to_csv(tmp_path / "bad.csv", index=False)
    with pytest.raises(ValueError, match="not a robustness table"):
        R.last_robustness(tmp_path / "bad.csv")


def test_a_config_without_the_claims_experiments_has_an_empty_study(config):
    config["experiments"] = {"tiny": {"substrate": "33kPa", "seeds": 1, "hours": 16.0,
                                      "record": "snapshots"}}
    validate_robustness(config)                     # no error: nothing to derive, nothing planned
    assert robustness_blocks(config) == {} and study_notes(config) == {}
    config["experiments"]["fmax_sweep"] = {"substrate": "33kPa", "seeds": 2, "hours": 16.0,
                                           "record": "snapshots", "grid": {"Fmax": [1600.0, 2500.0]}}
    assert list(robustness_blocks(config)) == ["robustness/fmax_sweep", "robustness_calibrated/fmax_sweep"]
    assert robustness_blocks(config)["robustness/fmax_sweep"]["grid"] == {"Fmax": [1600.0, 2500.0]}


def test_an_overlay_study_runs_the_same_copies_with_the_overlays_values(tmp_path, monkeypatch):
    from leadercells.studies.robustness.study import robustness_studies

    _yaml = yaml
    cfg = _yaml.safe_load(CONFIG.read_text())
    monkeypatch.chdir(tmp_path)
    (tmp_path / "over.yaml").write_text(_yaml.safe_dump({
        "substrates": {"21kPa": {"Fcable": 240.0}, "33kPa": {"Fcable": 600.0, "Fmax": 1500.0}},
        "experiments": {"fcable_sweep": {"set": {"Fmax": 1500.0}}}}))
    cfg["robustness"]["overlays"] = {"trial": "over.yaml"}
    assert robustness_studies(cfg) == ["robustness", "robustness_trial"]
    blocks = robustness_blocks(cfg)
    plain = {r.name: r for r in experiment_runs(cfg, "robustness/substrates")}
    over = {r.name: r for r in experiment_runs(cfg, "robustness_trial/substrates")}
    assert plain.keys() == over.keys()                           # the same runs, seeds and streams
    for name, run in over.items():
        assert run.seed == plain[name].seed and run.stream == plain[name].stream
        want = {"21kPa": {"Fcable": 240.0}, "33kPa": {"Fcable": 600.0, "Fmax": 1500.0}}.get(run.substrate, {})
        assert run.overrides == {**plain[name].overrides, **want}
        assert run.path.startswith("results/robustness_trial/substrates/runs/")
    # a sweep: its grid wins over the overlay, the overlay's experiments set over the block's
    fc = experiment_runs(cfg, "robustness_trial/fcable_sweep")
    assert {r.overrides["Fmax"] for r in fc} == {1500.0}
    assert sorted({r.overrides["Fcable"] for r in fc}) == [100.0, 500.0, 900.0]
    fm = experiment_runs(cfg, "robustness_trial/fmax_sweep")
    assert {r.overrides["Fcable"] for r in fm} == {blocks["robustness/fmax_sweep"]["set"]["Fcable"]}
    # a bad overlay is refused naming the key and the file
    (tmp_path / "over.yaml").write_text(_yaml.safe_dump({"substrates": {"50kPa": {"Fcable": 1.0}}}))
    with pytest.raises(ConfigError, match=r"robustness\.overlays\.trial \(over\.yaml\): substrates\.50kPa"):
        validate_robustness(cfg)
