"""The race (leadercells.studies.calibration.racing) on a planted problem: a candidate that leads the search
on three lucky seeds and one that truly holds more claims; only the race's new seeds tell them
apart. Also: the claims a winner gives up against Table 2 are named, the race resumes from its
journal without re-running a run and never reads another study's journal as its runs, its seeds are
new seeds of the search range, the start races beside Table 2 (the winner's curse of the
selected candidates and the race's means: test_curse.py, test_summaries.py)."""

import copy

import pandas as pd
import pytest
from testkit.calibration import PLANTED, fake_runs, race_config, search_table

from leadercells import ConfigError
from leadercells.studies.calibration import racing
from leadercells.studies.calibration import tables as cal_tables
from leadercells.studies.calibration import validation as cal_validation


@pytest.fixture
def config(tmp_path, monkeypatch):
    return race_config(tmp_path, monkeypatch)


def test_the_race_finds_the_planted_best_and_names_what_it_gives_up(config, tmp_path):
    calls = []
    journal = tmp_path / "race.jsonl"
    races = racing.race(config, search_table(), run=fake_runs(calls), journal=str(journal))
    assert sorted(races["trial"]) == [0, 1, 2]                  # the best 2 and Table 2
    assert set(races["seeds"]) == {"10003-10014"}               # new seeds after 10000-10002
    assert {t.seed for t in calls} == set(range(10003, 10015))
    win = racing.race_winner(races)
    assert int(win["trial"]) == 2 and win["held"] == 2          # the true best, not the lucky one
    assert races.set_index("trial").loc[1, "held"] == 0
    # Table 2 holds the velocity claim; the winner gives it up, and that is named
    assert racing.lost_claims(races, 2) == ["velocity"]
    assert racing.lost_claims(races, 0) == []
    best = cal_tables.best_trial(search_table(), races)
    assert int(best["trial"]) == 2 and best["lost_vs_table2"] == "velocity"
    assert best["race_n_seeds"] == 12

    # rerun: every run is read from the journal, none re-run, the same table
    again = racing.race(config, search_table(), run=fake_runs(more := []), journal=str(journal))
    assert more == []
    pd.testing.assert_frame_equal(again, races)

    # a journal cut by a kill mid-candidate: only the missing runs re-run
    lines = journal.read_text().splitlines(keepends=True)
    journal.write_text("".join(lines[:-5]) + lines[-5][:10])
    cut = racing.race(config, search_table(), run=fake_runs(rerun := []), journal=str(journal))
    assert len(rerun) == 5
    pd.testing.assert_frame_equal(cut, races)


def test_a_second_level_reuses_the_first_levels_runs(config, tmp_path):
    cfg = copy.deepcopy(config)
    cfg["calibration"]["race"] = {"keep": [2, 1], "seeds": [4, 6]}
    calls = []
    races = racing.race(cfg, search_table(), run=fake_runs(calls), journal=str(tmp_path / "r.jsonl"))
    level1 = races[races["level"] == 1]
    assert set(level1["seeds"]) == {"10003-10008"}
    # level 0: 3 candidates x 4 seeds x 3 substrates; level 1: the best and Table 2, 2 new seeds
    assert len(calls) == 3 * 4 * 3 + len(level1) * 2 * 3


def test_race_blocks_are_checked(config):
    for race, match in (({"keep": [2]}, r"calibration\.race\.seeds: missing"),
                        ({"keep": [2, 3], "seeds": [4, 6]}, "keep must not grow"),
                        ({"keep": [2], "seeds": [1]},
                         r"^calibration\.race\.seeds\.0: expected an integer >= 2, got 1 \(int\)$")):
        cfg = copy.deepcopy(config)
        cfg["calibration"]["race"] = race
        with pytest.raises(ConfigError, match=match):
            cal_validation.validate_calibration(cfg)


def test_a_stages_start_trial_is_not_a_second_candidate():
    table = search_table().assign(start=[True, False, False])
    again = table.iloc[[1]].assign(trial=3, start=True, table2=False)    # a later stage's start
    both = pd.concat([table, again], ignore_index=True)
    assert racing.candidates(both, 2) == [1, 2, 0]                     # trial 3 re-runs trial 1


def test_a_journal_of_another_study_is_not_read_as_this_races_runs(config, tmp_path, capsys,
                                                                   monkeypatch):
    """Study A's journal, then a race of study B with the same trial numbers and other values: B's
    rows are B's runs (as with a fresh journal), none of A's is read as B's."""
    monkeypatch.setitem(PLANTED, 2100.0, PLANTED[1000.0])     # B's trial 1: the lucky one's truth
    monkeypatch.setitem(PLANTED, 1100.0, PLANTED[2000.0])     # B's trial 2: the best's
    journal = str(tmp_path / "race.jsonl")
    racing.race(config, search_table(), run=fake_runs([]), journal=journal)       # study A
    other = search_table()
    for col in [c for c in other if c.startswith("Fmax@")]:
        other[col] = [1900.0, 1100.0, 2100.0]          # same trials, other values (Table 2 kept)
    calls = []
    b = racing.race(config, other, run=fake_runs(calls), journal=journal)
    alone = racing.race(config, other, run=fake_runs([]), journal=str(tmp_path / "fresh.jsonl"))
    pd.testing.assert_frame_equal(b, alone)
    # B re-ran every run but Table 2's (trial 0: the same values, the same runs, so reused)
    assert {(t.overrides["Fmax"], t.seed) for t in calls} == \
        {(f, s) for f in (1100.0, 2100.0) for s in range(10003, 10015)}
    assert b.set_index("trial").loc[1, "held"] == 2          # trial 1 of B: B's best, not A's lucky
    assert "not runs of this race" in capsys.readouterr().out
    # another model block: no row is this race's run any more
    cfg = copy.deepcopy(config)
    cfg["model"] = {**cfg["model"], "r_cut": 46.0}
    racing.race(cfg, other, run=fake_runs(again := []), journal=journal)
    assert len(again) == 3 * 12 * 3


def test_the_start_races_beside_table2_and_stays_unless_a_set_holds_every_part(config, tmp_path):
    """calibration.start: the first stage's start (not Table 2) runs at every level as a
    reference; ship all_held keeps it unless a candidate holds every weighed part by its bound."""
    table = search_table().assign(stage="calibration", start=[True, False, False])
    start = table.iloc[[1]].assign(trial=3, start=True, table2=False, loss=9.0)
    start[[c for c in start if c.startswith("Fmax@")]] = 2000.0          # the start: the true best
    table = pd.concat([table, start], ignore_index=True)
    assert racing.references(table) == [0, 3]
    assert racing.candidates(table, 1) == [1, 0, 3]                  # the start wherever it ranks
    cfg = copy.deepcopy(config)
    cfg["calibration"]["race"] = {"keep": [1, 1], "seeds": [4, 12]}
    races = racing.race(cfg, table, run=fake_runs([]), journal=str(tmp_path / "r.jsonl"))
    last = races[races["level"] == 1]
    assert set(last["trial"]) == {0, 3} | set(last["trial"]) and {0, 3} <= set(last["trial"])
    assert last.set_index("trial")["reference"].to_dict()[3]
    # the start holds 2 of 3 parts at 12 seeds: no candidate holds all 3, so the start stays
    assert int(races[(races["trial"] == 3) & (races["level"] == 1)]["held"].iloc[0]) == 2
    assert int(racing.race_winner(races, "all_held")["trial"]) == 3
    full = races.assign(held=races["held"].where(races["trial"] != 1, 3), feasible=True)
    full.loc[(full["trial"] == 1), "level"] = 1
    assert int(racing.race_winner(full, "all_held")["trial"]) == 1   # a set holding all 3 ships


def test_race_seeds_from_first_seed_must_be_new(config):
    cfg = copy.deepcopy(config)
    cfg["calibration"]["race"] = {"keep": [2], "seeds": [12], "first_seed": 10020}
    assert list(racing.race_seeds(cfg, 3)) == [10020, 10021, 10022]
    cal_validation.validate_calibration(cfg)
    cfg["calibration"]["race"]["first_seed"] = 9990
    with pytest.raises(ConfigError, match="outside seed_ranges.search"):
        cal_validation.validate_calibration(cfg)
    cfg["calibration"]["race"]["first_seed"] = 10001
    with pytest.raises(ConfigError, match=r"overlap the search's own \(10000-10002\)"):
        cal_validation.validate_calibration(cfg)
