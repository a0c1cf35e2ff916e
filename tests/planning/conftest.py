"""The planning tests' shipped config (a module's own ``config`` fixture overrides it)."""
from __future__ import annotations

import pytest
import yaml
from testkit import ROOT


@pytest.fixture()
def config():
    return yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
