"""The ledger of looks at the held-out seeds (leadercells.planning.ledger): a look appends one row,
a final look at a range any look has seen is refused (in the workflow before any job), the tests
never write the repository's ledger, and the repository's ledger is well formed."""

import copy
from pathlib import Path

import pandas as pd
import pytest
import yaml
from conftest import CONFIG, ROOT
from testkit.workflow import snakemake, workdir

from leadercells import ConfigError
from leadercells.planning import ledger


def test_a_look_appends_one_row_and_a_final_look_is_refused_a_second_time(tmp_path):
    path = tmp_path / "ledger.csv"
    ledger.record("robustness_calibrated", range(1000, 1024), "yes 6, no 5", "abc", path=path,
                  checkout=ROOT, date="2026-12-23 20:00 UTC")
    ledger.check_final("robustness_calibrated", range(2000, 2024), path)      # a fresh range
    row = ledger.record("robustness_calibrated", range(2000, 2024), "yes 7, no 4", "abc",
                        kind="final", path=path, checkout=ROOT)
    table = ledger.read_ledger(path)
    assert list(table.columns) == ledger.COLUMNS and len(table) == 2
    assert table.iloc[1].to_dict() == row and row["seeds"] == "2000-2023" and row["n_seeds"] == "24"
    assert row["tree"] in ("clean", "dirty") and row["commit"] != "unknown"
    for seeds in (range(2000, 2024), range(2023, 2030), range(990, 1001)):
        with pytest.raises(ConfigError, match=r"robustness\.final: seeds .* had (its final look|a look)"):
            ledger.check_final("robustness", seeds, path)
    ledger.check_final("robustness", range(2024, 2048), path)               # untouched: allowed
    # after the final look the range is spent: no look, final or not; others stay open
    with pytest.raises(ConfigError, match=r"robustness\.first_seed: seeds 2010-2030 overlap 2000-2023"):
        ledger.check_closed("robustness", range(2010, 2031), path)
    ledger.check_closed("robustness", range(1000, 1024), path)


def test_verdict_counts_read_a_robustness_tables_words():
    table = pd.DataFrame({"verdict": ["reproduced", "partly", "not reproduced", "reproduced",
                                      "not testable"],
                          "verdict_strict": ["partly", "partly", "not reproduced", "reproduced",
                                             "not testable"]})
    assert ledger.verdict_counts(table) == "yes 2, partly 1, no 1, n/t 1; strict yes 1, partly 2, no 1, n/t 1"


def test_the_tests_write_a_temporary_ledger(_heldout_ledger):
    assert ledger.ledger_path() == Path(_heldout_ledger)
    assert not Path(_heldout_ledger).resolve().is_relative_to(ROOT.resolve())


def test_the_repositorys_ledger_is_well_formed():
    table = ledger.read_ledger(ROOT / ledger.DEFAULT)
    assert list(table.columns) == ledger.COLUMNS and len(table)
    assert set(table["source"]) <= {"run", "backfilled"} and set(table["kind"]) <= {"look", "final"}
    assert set(table["tree"]) <= {"clean", "dirty", "unknown"}
    spans = [tuple(map(int, s.split("-"))) for s in table["seeds"]]
    assert all(a <= b for a, b in spans)
    finals = table[table["kind"] == "final"]
    for _, f in finals.iterrows():       # a final look's range: no other look overlaps it
        a, b = map(int, f["seeds"].split("-"))
        assert sum(1 for lo, hi in spans if lo <= b and a <= hi) == 1
        assert f["source"] == "run" and f["tree"] == "clean"


def test_the_workflow_refuses_a_second_final_look_before_any_job(tmp_path, monkeypatch):
    cfg = yaml.safe_load(CONFIG.read_text())
    cfg["robustness"].update(first_seed=2000, final=True)
    work = workdir(tmp_path, cfg)
    path = tmp_path / "ledger.csv"
    monkeypatch.setenv(ledger.ENV, str(path))
    ok = snakemake(work, "-n", "robustness_calibrated")
    assert ok.returncode == 0, ok.stderr[-2000:]
    ledger.record("robustness_calibrated", range(2000, 2024), "yes 7", "abc", kind="final", path=path)
    again = snakemake(work, "-n", "robustness_calibrated")
    assert again.returncode != 0
    assert "robustness.final: seeds 2000-2023 had its final look already" in again.stdout + again.stderr
    cfg["robustness"]["final"] = False                  # nor a plain look at the spent range
    work = workdir(tmp_path / "plain", cfg)
    plain = snakemake(work, "-n", "robustness")
    assert plain.returncode != 0 and "a spent range is not looked at again" in plain.stdout + plain.stderr


def test_the_final_look_judged_the_shipped_set(monkeypatch):
    """The ledger's final look at the calibrated overlay is of config/calibrated.yaml as shipped."""
    from leadercells.studies.robustness.study import load_overlay

    monkeypatch.chdir(ROOT)
    table = ledger.read_ledger(ROOT / ledger.DEFAULT)
    final = table[(table["kind"] == "final") & (table["study"] == "robustness_calibrated")]
    cfg = yaml.safe_load(CONFIG.read_text())
    assert final.iloc[-1]["parameter_set"] == ledger.parameter_set(cfg, load_overlay(cfg, "calibrated"))


def test_a_file_only_key_keeps_the_sets_name_and_a_model_key_renames_it():
    """checkpoint_interval changes what a run file keeps, not a number: the set judged keeps its
    name (and its ledger rows); dt changes the run, so the name changes."""
    cfg = yaml.safe_load(CONFIG.read_text())
    name = ledger.parameter_set(cfg)
    other = copy.deepcopy(cfg)
    other["model"]["checkpoint_interval"] = 0.0
    assert ledger.parameter_set(other) == name
    other["model"].pop("checkpoint_interval")
    assert ledger.parameter_set(other) == name
    other["model"]["dt"] = 0.5 * cfg["model"]["dt"]
    assert ledger.parameter_set(other) != name


def test_the_tree_is_dirty_for_any_tracked_change_but_the_ledgers_own_rows(tmp_path):
    """A look writes its rows one after another into docs/heldout_ledger.csv: the later rows must
    not read the earlier ones as a dirty tree; any other tracked change (a subfolder included,
    whatever folder the state is read from) is dirty."""
    import subprocess

    def git(*args):
        subprocess.run(["git", "-C", str(tmp_path), *args], check=True, capture_output=True)
    (tmp_path / "docs").mkdir()
    (tmp_path / "src").mkdir()
    (tmp_path / "docs" / "heldout_ledger.csv").write_text("date\n")
    (tmp_path / "src" / "model.py").write_text("x = 1\n")
    git("init", "-q")
    git("-c", "user.name=t", "-c", "user.email=t@t", "add", ".")
    git("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "start")
    assert ledger.checkout_state(tmp_path)[1] == "clean"
    (tmp_path / "docs" / "heldout_ledger.csv").write_text("date\nrow\n")
    assert ledger.checkout_state(tmp_path)[1] == "clean"
    assert ledger.checkout_state(tmp_path / "src")[1] == "clean"
    (tmp_path / "src" / "model.py").write_text("x = 2\n")
    assert ledger.checkout_state(tmp_path)[1] == "dirty"
    assert ledger.checkout_state(tmp_path / "docs")[1] == "dirty"
    (tmp_path / "untracked.txt").write_text("")
    git("checkout", "src/model.py")
    assert ledger.checkout_state(tmp_path)[1] == "clean"
