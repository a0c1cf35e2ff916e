"""The race's means (leadercells.studies.calibration.summaries): each level's runs."""
import math

import pandas as pd
import pytest
from testkit.calibration import fake_runs, race_config, raced

from leadercells.studies.calibration import summaries
from leadercells.studies.calibration.block import row_values
from leadercells.studies.calibration.trial import trial_tasks


@pytest.fixture
def config(tmp_path, monkeypatch):
    return race_config(tmp_path, monkeypatch)


def test_race_means_are_the_levels_runs(config, tmp_path):
    cfg, table, races, journal = raced(config, tmp_path)
    m = summaries.race_means(cfg, table, races, journal)
    assert len(m) == len(races) * 3
    row = m[(m["trial"] == 2) & (m["level"] == 1) & (m["substrate"] == "21kPa")].iloc[0]
    runs = pd.DataFrame(fake_runs([])(cfg, trial_tasks(
        cfg, row_values(table.set_index("trial").loc[2]), range(10003, 10011))))
    runs = runs[runs["substrate"] == "21kPa"]
    assert row["n_runs"] == 8 and math.isclose(row["leader_pct_border"], runs["leader_pct_border"].mean())
