"""leadercells.measure.events.config: the events block checked by the schema's words, the
shipped block and the schema agree."""

import pytest
from testkit.events import config

import leadercells as lc
from leadercells.measure import events as ev


def test_event_config_names_the_bad_key():
    """The schema's words (leadercells.planning.schema), as a ConfigError naming the key: what was
    expected, what was given; the one cross-key check (deep_interior >= edge_width) in Python."""
    with pytest.raises(lc.ConfigError,
                       match=r"^analysis.events.map_radius: expected a number > 0, got -1 \(int\)$"):
        config(map_radius=-1)
    with pytest.raises(lc.ConfigError, match=r"^analysis.events.controls_per_event: expected an "
                       r"integer >= 1, got 2.5 \(float\)$"):
        config(controls_per_event=2.5)
    with pytest.raises(lc.ConfigError, match=r"^analysis.events.onset_lags_min: expected a "
                       r"non-empty list, each distinct, got '0' \(str\)$"):
        config(onset_lags_min="0")
    with pytest.raises(lc.ConfigError, match=r"^analysis.events.seed: missing \(required: "):
        ev.event_config({"piv_interval": 1, "piv_grid": 1,
                         "events": {k: 1 for k in ev.EVENT_KEYS if k != "seed"}})
    with pytest.raises(lc.ConfigError, match=r"^analysis.events.deep_interior: expected a distance "
                       r">= edge_width"):
        config(deep_interior=1.0, edge_width=2.0)


def test_shipped_event_config_and_schema_agree():
    import yaml
    from testkit import CONFIG, ROOT

    schema = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
    events = schema["properties"]["analysis"]["properties"]["events"]
    assert set(events["required"]) == set(events["properties"]) == set(ev.EVENT_KEYS)
    cfg = ev.event_config(yaml.safe_load(CONFIG.read_text())["analysis"])
    assert cfg["onset_lags_min"] == [-120, -60, -30, -15, 0] and cfg["division_lags_min"] == [-60, -30, -15, 5]
    assert list(ev.lag_axis(cfg)) == [-120, -60, -30, -15, 0, 5]
    assert ev.map_axis(cfg).size == 21 and ev.map_axis(cfg)[0] == -100.0
