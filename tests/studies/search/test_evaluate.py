"""Runs evaluated in process (leadercells.studies.search.evaluate): a row is a function of its task alone,
whether run here or in a pool, and equals what the workflow's run file and summary give."""

import copy

import pandas as pd
import pytest
import yaml
from conftest import CONFIG

import leadercells as lc
from leadercells.measure.summary import measure_summary
from leadercells.planning.experiments import snapshot_times
from leadercells.studies.search.evaluate import Task, run_task, run_tasks


@pytest.fixture
def small():
    cfg = yaml.safe_load(CONFIG.read_text())
    cfg["substrates"]["33kPa"].update(n_cells=60, diameter=136.0)
    cfg["analysis"]["measure_time"] = 0.5
    return cfg


def test_rows_do_not_depend_on_the_pool_and_match_the_run_file(small, tmp_path):
    tasks = [Task("33kPa", 10000, 0.5, {"Fmax": 2500.0}, 0, {"point": 0}),
             Task("33kPa", 10001, 0.5, {"Fmax": 1600.0}, 7, {"point": 1})]
    here = pd.DataFrame(run_tasks(small, tasks, 1)).drop(columns="wall_s")
    pooled = pd.DataFrame(run_tasks(small, tasks, 2)).drop(columns="wall_s")
    pd.testing.assert_frame_equal(here, pooled)
    assert list(here["point"]) == [0, 1] and (here["status"] == "ok").all()
    # the same run through a run file, as the simulate and summary rules do it
    ds = lc.simulate(substrate="33kPa", seed=10001, hours=0.5, config=small,
                     overrides={"Fmax": 1600.0}, record=snapshot_times(small, 0.5), stream=7)
    lc.io.write_dataset(ds, tmp_path / "run.nc")
    values = measure_summary(lc.io.read_dataset(tmp_path / "run.nc"), small["analysis"])
    for k, v in values.items():
        assert here.loc[1, k] == pytest.approx(v, nan_ok=True), k


def test_an_unstable_run_is_a_row_with_its_status(small):
    cfg = copy.deepcopy(small)
    row = run_task(cfg, Task("33kPa", 10000, 0.5, {"max_step_fraction": 1e-6}, 0, {}))
    assert row["status"] == "unstable" and "leader_pct_border" not in row
    assert "step" in row["error"]
