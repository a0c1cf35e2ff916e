"""The code's lint (pyproject.toml, [tool.ruff]): pyflakes (F), pycodestyle (E, W) and no blanket
``# noqa`` (PGH004) over src, tests, workflow/scripts and benchmarks. An unused import, an
undefined name or a bare ``noqa`` fails here, as under ``ruff check``."""

import shutil
import subprocess
import sys
from pathlib import Path

from testkit import ROOT

CHECKED = ("src", "tests", "workflow/scripts", "benchmarks")


def _ruff() -> list[str]:
    exe = shutil.which("ruff") or str(Path(sys.executable).with_name("ruff"))
    return [exe]


def test_ruff_check_is_clean():
    out = subprocess.run(_ruff() + ["check", "--no-cache", *CHECKED], cwd=ROOT,
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stdout + out.stderr


def test_ruff_check_fails_on_an_unused_import_and_a_blanket_noqa(tmp_path):
    """The configuration in force rejects what it is meant to reject (so the clean run above
    is not a check that cannot fail)."""
    bad = tmp_path / "bad.py"
    bad.write_text('import os\n\nx = undefined_name  # noqa\n')
    out = subprocess.run(_ruff() + ["check", "--no-cache", "--config", str(ROOT / "pyproject.toml"),
                                    str(bad)], cwd=tmp_path, capture_output=True, text=True,
                         timeout=300)
    assert out.returncode == 1, out.stdout + out.stderr
    assert "F401" in out.stdout and "PGH004" in out.stdout, out.stdout
