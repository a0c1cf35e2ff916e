"""leadercells.measure.summary: the default summary's measurement adds the finger columns after
the old ones and leaves those alone."""

from __future__ import annotations

import numpy as np

from leadercells.measure.columns import FINGER_COLUMNS


def test_the_summary_adds_the_finger_columns_after_the_old_ones_and_leaves_them_alone():
    import leadercells as lc
    from leadercells.config.params import default_config
    from leadercells.measure.morphology import morphology_of_run
    from leadercells.measure.observables import measure_run
    from leadercells.measure.summary import measure_summary
    from leadercells.planning.experiments import snapshot_times

    cfg = default_config()
    a = {**cfg["analysis"], "measure_time": 1.0}
    ds = lc.simulate("9.4kPa", seed=1, hours=1.0, record=snapshot_times({"analysis": a}, 1.0))
    got = measure_summary(ds, a)
    old = measure_run(ds, 1.0, tuple(a["band"]), float(a["piv_interval"]), float(a["piv_grid"]))
    old.update(morphology_of_run(ds, 1.0, a))
    assert list(got)[: len(old)] == list(old) and list(got)[len(old):] == list(FINGER_COLUMNS)
    for k, v in old.items():
        assert got[k] == v or (np.isnan(got[k]) and np.isnan(v)), k
