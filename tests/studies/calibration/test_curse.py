"""The winner's curse on the selected candidates (leadercells.studies.calibration.curse), on the
planted race: a level's curse reads only the seeds that level adds, both sides Hedges-corrected,
the references apart; a t interval over candidates."""
import math

import numpy as np
import pandas as pd
import pytest
from scipy.stats import t as student
from testkit.calibration import fake_runs, race_config, raced

from leadercells.claims import definitions
from leadercells.claims import margins as mg
from leadercells.studies.calibration import curse
from leadercells.studies.calibration.block import row_values
from leadercells.studies.calibration.trial import trial_tasks


@pytest.fixture
def config(tmp_path, monkeypatch):
    return race_config(tmp_path, monkeypatch)


def test_a_levels_curse_reads_only_the_seeds_it_adds(config, tmp_path):
    cfg, table, races, journal = raced(config, tmp_path)
    c = curse.curse_table(cfg, table, races, journal)
    one = c[c["level"] == 1]
    assert set(one["seeds_new"]) == {"10007-10010"} and set(c[c["level"] == 0]["seeds_new"]) == {"10003-10006"}
    assert set(c.loc[c["trial"] == 0, "role"]) == {"reference"}          # Table 2: unselected
    assert set(c.loc[c["trial"] != 0, "role"]) == {"selected"}
    # the level-1 candidate's race estimate: its runs on 10007-10010 alone
    row = one[(one["role"] == "selected")].iloc[0]
    runs = pd.DataFrame(fake_runs([])(cfg, trial_tasks(
        cfg, row_values(table.set_index("trial").loc[int(row["trial"])]), range(10007, 10011))))
    expect = mg.margin(definitions.PARTS[row["part"]], {"substrates": runs}, 1.0)
    assert math.isclose(row["race"], expect)
    j_new, j_search = 1 - 3 / (4 * 6 - 1), 1 - 3 / (4 * 4 - 1)     # df = 4 + 4 - 2, 3 + 3 - 2
    assert math.isclose(row["curse_g"], j_new * row["race"] - j_search * row["search"])
    assert math.isclose(curse.hedges_j(14), 0.9454545454545454)


def test_the_summary_is_a_t_interval_over_candidates(config, tmp_path):
    cfg, table, races, journal = raced(config, tmp_path)
    c = curse.curse_table(cfg, table, races, journal)
    s = curse.curse_summary(c).set_index(["level", "role"])
    per = c[(c["level"] == 0) & (c["role"] == "selected")].groupby("trial")["curse_g"].mean()
    half = student.ppf(0.975, len(per) - 1) * per.std(ddof=1) / math.sqrt(len(per))
    got = s.loc[(0, "selected")]
    assert got["candidates"] == 2 and math.isclose(got["mean"], per.mean())
    assert math.isclose(got["high"] - got["low"], 2 * half)
    assert np.isnan(s.loc[(1, "selected"), "low"])                  # one candidate: no interval
