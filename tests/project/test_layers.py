"""The layers of the package (pyproject.toml, [tool.importlinter]): each folder imports only from
the layers below it. An import that runs up (a core module importing a study, planning importing
a study, measure importing a figure) fails here."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

from testkit import ROOT


def test_every_layer_imports_only_from_the_layers_below_it():
    exe = shutil.which("lint-imports") or str(Path(sys.executable).with_name("lint-imports"))
    env = dict(os.environ)
    # the package of this checkout (the same src/ the tests import), not another install
    src = str(ROOT / "src")
    env["PYTHONPATH"] = os.pathsep.join([src] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    out = subprocess.run([exe, "--no-cache"], cwd=ROOT, env=env, capture_output=True, text=True,
                         timeout=300)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "1 kept, 0 broken" in out.stdout, out.stdout
