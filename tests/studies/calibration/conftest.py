"""The calibration's tests' shipped config (test_racing.py, test_curse.py and test_summaries.py
override ``config`` with the planted race's: testkit.calibration.race_config)."""
import pytest
import yaml
from testkit import CONFIG


@pytest.fixture
def config():
    cfg = yaml.safe_load(CONFIG.read_text())
    cfg["calibration"].pop("first_seed")       # the tests' seeds start the search range,
    cfg["calibration"]["race"].pop("first_seed")   # the race's right after them
    return cfg
