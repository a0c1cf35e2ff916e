"""leadercells.core.record: the run file's output contract (docs/netcdf.md: variables, dtypes,
attributes) and its round trip through leadercells.core.io."""

import numpy as np
import pytest
from testkit import CONFIG

import leadercells as lc


def test_output_contract_and_roundtrip(tmp_path):
    ds = lc.simulate("9.4kPa", 0, hours=1.0, config=CONFIG, record=[0.0, 0.5, 1.0])
    assert list(ds.time.values) == pytest.approx([0.0, 0.5, 1.0])
    assert len(ds.summary_time) == 13
    alive = np.isfinite(ds.x.values)
    assert alive[0].sum() == 325 and (ds.parent.values[:325] == -1).all()
    born = ds.parent.values >= 0
    assert (ds.birth_time.values[born] > 0).all()
    assert ds.attrs["seed"] == 0 and "Fmax" in ds.attrs["params"]
    for k in range(3):
        b = ds.border.values[k] == 1
        r = ds.border_rank.values[k]
        assert set(r[b]) == set(range(b.sum()))                      # a full ranking
        assert np.isnan(ds.H.values[k][~b]).all()
        assert (ds.leader.values[k] <= ds.border.values[k]).all()
    path = lc.io.write_dataset(ds, tmp_path / "run.nc")
    back = lc.io.read_dataset(path)
    np.testing.assert_array_equal(back.x.values, ds.x.values)
    assert back.x.dtype == np.float32 and back.attrs["substrate"] == "9.4kPa"
    assert [p.name for p in tmp_path.iterdir()] == ["run.nc"]
