"""leadercells.studies.leaders.study: the leaders block's defaults and checks; the shipped block,
the schema and config/README.md agree."""

import pytest

from leadercells.config.params import ConfigError
from leadercells.studies.leaders.study import DEFAULTS, leader_settings


def test_leader_settings_fill_defaults_and_name_a_bad_key():
    s = leader_settings({})
    assert s["horizons_min"] == [30.0, 60.0, 120.0] and s["folds"] == 6
    with pytest.raises(ConfigError, match=r"leaders\.folds"):
        leader_settings({"leaders": {"folds": 1}})
    with pytest.raises(ConfigError, match=r"leaders\.horizon: unknown key"):
        leader_settings({"leaders": {"horizon": [30]}})
    with pytest.raises(ConfigError, match=r"leaders\.boosting\.max_iter"):
        leader_settings({"leaders": {"boosting": {"max_iter": 0}}})
    with pytest.raises(ConfigError, match=r"leaders\.horizons_min"):
        leader_settings({"leaders": {"horizons_min": [30, -5]}})


def test_shipped_leaders_block_schema_and_readme_agree():

    import yaml
    from testkit import ROOT as root

    from leadercells.studies.leaders.study import LEADER_KEYS
    config = yaml.safe_load((root / "config" / "config.yaml").read_text())
    schema = yaml.safe_load((root / "workflow" / "schemas" / "config.schema.yaml").read_text())
    assert set(schema["properties"]["leaders"]["properties"]) == set(LEADER_KEYS)
    s = leader_settings(config)
    assert {k: s[k] for k in LEADER_KEYS} == {**DEFAULTS, "horizons_min": [30.0, 60.0, 120.0]}
    readme = (root / "config" / "README.md").read_text()
    part = readme[readme.index("## `leaders:`"):]
    assert all(f"| `{k}` |" in part for k in LEADER_KEYS)
