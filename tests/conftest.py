import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "config" / "config.yaml"


@pytest.fixture
def config_path():
    return CONFIG


def quiet_overrides(**extra):
    """Overrides that switch off noise, border forces and division (for known-answer tests)."""
    base = dict(sigma0=0.0, sigma1=0.0, Fmax=0.0, Fcable=0.0, F0=0.0, bending=False, T0=1e12)
    base.update(extra)
    return base
