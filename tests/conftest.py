"""Fixtures and hooks shared by every test; the helpers themselves live in tests/testkit
(``from testkit import CONFIG, ROOT, quiet_overrides, ...``)."""

import pytest

# tests still written `from conftest import ...` (pytest's pythonpath puts tests/ on sys.path,
# so this file is importable by that name too): the same names, from their one home
from testkit import (
    CONFIG,
    ROOT,
    brute_sector_neighbours,
    ellipse,
    hex_disc,
    hex_patch,
    quiet_overrides,
    state_at,
)

__all__ = ["CONFIG", "ROOT", "brute_sector_neighbours", "ellipse", "hex_disc", "hex_patch",
           "quiet_overrides", "state_at"]


@pytest.fixture(autouse=True, scope="session")
def _heldout_ledger(tmp_path_factory):
    """Every test (and every workflow it starts) writes its looks at held-out seeds to a
    temporary ledger, never to the repository's docs/heldout_ledger.csv."""
    import os

    from leadercells.planning.ledger import ENV

    old = os.environ.get(ENV)
    os.environ[ENV] = str(tmp_path_factory.mktemp("ledger") / "heldout_ledger.csv")
    yield os.environ[ENV]
    if old is None:
        os.environ.pop(ENV, None)
    else:
        os.environ[ENV] = old


@pytest.fixture(scope="module")
def loaded_config():
    """The shipped config as leadercells.load_config reads it (defaults merged), once per module."""
    import leadercells as lc

    return lc.load_config(CONFIG)


@pytest.fixture
def config_path():
    return CONFIG


#: The tests that run a workflow end to end (each a few minutes of Snakemake jobs): collected
#: first, so that under pytest-xdist (pyproject's addopts: -n 2) each starts on a worker while the
#: other worker runs the many short tests, and the suite ends when the longest part does.
LONG_TESTS = ("test_tiny_workflow_end_to_end", "test_sensitivity_and_calibrate_end_to_end",
              "test_tiny_numerics_study_end_to_end")


def pytest_collection_modifyitems(session, config, items):
    items.sort(key=lambda item: item.originalname not in LONG_TESTS)
