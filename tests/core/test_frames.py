"""leadercells.core.frames: the frames a run records are today's, and every caller takes the one
frames function (issue 23: a refactoring moves no number)."""


import pytest

from leadercells.core.frames import record_frames
from leadercells.planning.experiments import (
    experiment_runs,
    snapshot_times,
)
from leadercells.planning.experiments import record_frames as run_record_frames
from leadercells.studies.numerics.plan import stat_frames, study_plan


@pytest.mark.parametrize("hours, t, piv, dt, want", [
    (20.0, 16.0, 1 / 6, None, [0.0, 15.833333333333334, 16.0, 20.0]),
    (16.0, 16.0, 1 / 6, None, [0.0, 15.833333333333334, 16.0]),
    (12.0, 8.0, 0.5, None, [0.0, 7.5, 8.0, 12.0]),
    (16.0, 16.0, 1 / 6, 1 / 24, [0.0, 15.833333333333332, 16.0]),
    (16.0, 16.0, 1 / 6, 1 / 60, [0.0, 15.833333333333334, 16.0]),
    (18.0, 16.0, 0.2, 1 / 12, [0.0, 15.833333333333332, 16.0, 18.0]),   # PIV frame on the dt grid
])
def test_record_frames_are_todays(hours, t, piv, dt, want):
    assert record_frames(hours, t, piv, dt) == want


def test_every_caller_takes_the_one_frames_function(loaded_config):
    a = loaded_config["analysis"]
    assert snapshot_times(loaded_config, 24.5) == record_frames(24.5, a["measure_time"], a["piv_interval"])
    run = next(r for r in experiment_runs(loaded_config, "fmax_sweep"))
    assert run_record_frames(run, loaded_config) == record_frames(run.hours, a["measure_time"],
                                                           a["piv_interval"])
    plan = study_plan(loaded_config)
    for s in plan.statistical:
        assert stat_frames(plan, s.dt) == record_frames(plan.stat_hours, plan.measure_time,
                                                        plan.piv_interval, s.dt)
