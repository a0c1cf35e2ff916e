"""The project stands on its own: no file points outside the repository, and docs/model.md states
the model the code runs (every equation, every knob, Tables 1 and 2 as the config holds them)."""

import re
import subprocess
from pathlib import Path

import pytest

from leadercells.config.params import SUBSTRATE_KEYS, MODEL_KEYS, default_config

ROOT = Path(__file__).resolve().parents[1]
MODEL_DOC = (ROOT / "docs" / "model.md").read_text()
# spelled in pieces so that this file does not match itself
OUTSIDE = ["../" + "shared", "MODEL" + ".md", "paper" + ".md"]


def tracked_files():
    try:
        out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True,
                             check=True).stdout.split()
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git checkout")
    return [ROOT / f for f in out if (ROOT / f).is_file()]


def test_no_file_refers_outside_the_repository():
    found = []
    for path in tracked_files():
        try:
            text = path.read_text()
        except UnicodeDecodeError:
            continue                                           # images
        for n, line in enumerate(text.splitlines(), 1):
            found += [f"{path.relative_to(ROOT)}:{n}: {word}" for word in OUTSIDE if word in line]
    assert not found, "\n".join(found)


def test_model_doc_states_every_equation_and_knob():
    for k in range(1, 8):
        # an equation is a code line of the page ending in its label
        assert re.search(rf"^ {{4,}}\S.*\(Eq {k}\)$", MODEL_DOC, re.M), f"Eq {k} is not written out"
    knobs = [k for k in MODEL_KEYS if k not in SUBSTRATE_KEYS]
    missing = [k for k in knobs if f"`{k}" not in MODEL_DOC]
    assert not missing, missing
    for k in SUBSTRATE_KEYS:
        if k not in ("diameter", "n_cells"):
            assert re.search(rf"^\| {k} \|", MODEL_DOC, re.M), f"Table 2 has no row {k}"
    for claim in range(1, 12):
        assert re.search(rf"^{claim}\. ", MODEL_DOC, re.M), f"claim {claim}"


def _table_rows(first_cell):
    return {m.group(1): [c.strip() for c in m.group(2).split("|")]
            for m in re.finditer(rf"^\| ({first_cell}) \|(.*)\|$", MODEL_DOC, re.M)}


def test_model_doc_tables_are_the_shipped_parameters():
    subs = default_config()["substrates"]
    order = ["9.4kPa", "21kPa", "33kPa"]
    rows = _table_rows("|".join(k for k in SUBSTRATE_KEYS if k not in ("diameter", "n_cells")))
    for key, cells in rows.items():
        for sub, cell in zip(order, cells[1:4]):
            assert float(cell) == subs[sub][key], (key, sub, cell)
    table1 = _table_rows(r"9\.4 kPa|21 kPa|33 kPa")
    for sub in order:
        cells = table1[sub.replace("kPa", " kPa")]
        assert float(cells[0]) == subs[sub]["diameter"] and int(cells[1]) == subs[sub]["n_cells"]
