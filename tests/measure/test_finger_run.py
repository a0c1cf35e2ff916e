"""leadercells.measure.finger_run: the finger columns of a run file equal the array functions
on its frame."""

from __future__ import annotations

import pytest

from leadercells.config.params import ConfigError
from leadercells.measure import finger_measure as fm
from leadercells.measure import finger_run as fr
from leadercells.measure import front
from leadercells.measure.columns import FINGER_COLUMNS


def test_fingers_of_run_equals_the_array_functions_on_its_frame():
    import leadercells as lc
    from leadercells.measure.observables import border_polygon, frame

    ds = lc.simulate("21kPa", seed=3, hours=1.0, record=[0.0, 5 / 6, 1.0])
    analysis = {"piv_interval": 1 / 6, "piv_grid": 16.0, "finger_cell_length": 15.0}
    got = fr.fingers_of_run(ds, 1.0, analysis)
    assert tuple(got) == FINGER_COLUMNS
    f = frame(ds, 1.0)
    loop = border_polygon(f["xy"], f["border_rank"])
    inner = f["xy"][(f["border_rank"] < 0) & ~f["detached"]]
    prots = fm.protrusions(loop, inner, 15.0)
    assert got["spike_count"] + got["finger_count"] + got["lobe_count"] == len(prots)
    assert got["front_roughness"] == front.roughness(loop)["w"]
    with pytest.raises(ConfigError, match="finger_cell_length"):
        fr.fingers_of_run(ds, 1.0, {**analysis, "finger_cell_length": 0})
