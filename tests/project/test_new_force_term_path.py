"""The new-force-term path, tried as a new user would in a copy of the checkout (docs/api.md,
"Extending"; docs/force_terms.md, "Adding a force term"): a term is its function and its entry in
`forces.TERMS` (model/forces.py), its parameter's entry in the packaged schema (Params' fields
are the schema's entries, so config/params.py is not edited; the schema's default keeps the
config files as they are) and its row in docs/force_terms.md. The copy runs the model with the
new term: at its default (0) the run's data are the model's without it, bit for bit; switched on
(`overrides`, as `--set Fpush=...`) it pushes the border outward. The files it had to touch are
counted by content hash: 3."""

import hashlib
import json
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = next(p for p in Path(__file__).resolve().parents if (p / "pyproject.toml").is_file())

FORCES = "src/leadercells/model/forces.py"
SCHEMA = "src/leadercells/data/config.schema.yaml"
DOC = "docs/force_terms.md"

TERM = '''

def _push(x, v, eta, inp: Inputs, p: Params) -> np.ndarray:
    """A constant push Fpush along the outward normal of every border cell, (L,) um/h^2."""
    return np.full(len(inp.loop), p.Fpush)
'''

RUN = r'''
import hashlib, json, sys
import numpy as np
import leadercells as lc

def digest(ds):
    return hashlib.sha256(b"".join(ds[v].values.tobytes() for v in sorted(ds.data_vars))).hexdigest()

def mean_radius(ds):
    x = np.stack([ds["x"].values[-1], ds["y"].values[-1]], axis=1).astype(float)
    x = x[np.isfinite(x[:, 0])]
    return float(np.linalg.norm(x - x.mean(axis=0), axis=1).mean())

out = {}
for name, over in (("default", None), ("zero", {"Fpush": 0.0}), ("on", {"Fpush": 3000.0})):
    if name != "default" and "Fpush" not in lc.Params.__dataclass_fields__:
        continue
    ds = lc.simulate("33kPa", seed=3, hours=0.5, overrides=over, record="full")
    out[name] = {"digest": digest(ds), "radius": mean_radius(ds)}
print(json.dumps(out))
'''


def _run(src: Path) -> dict:
    env = {"PYTHONPATH": str(src), "PATH": "/usr/bin:/bin", "OMP_NUM_THREADS": "1",
           "OPENBLAS_NUM_THREADS": "1"}
    out = subprocess.run([sys.executable, "-c", RUN], env=env, capture_output=True, text=True,
                         timeout=600, check=False)
    assert out.returncode == 0, out.stderr[-3000:]
    return json.loads(out.stdout.strip().splitlines()[-1])


def _hashes(root: Path) -> dict[str, str]:
    return {p.relative_to(root).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in root.rglob("*") if p.is_file() and "__pycache__" not in p.parts}


def _copy(tmp: Path) -> Path:
    files = subprocess.run(["git", "ls-files", "src", "docs"], cwd=ROOT, capture_output=True,
                           text=True, check=True).stdout.split()
    for f in files:
        if (ROOT / f).is_file():
            (tmp / f).parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(ROOT / f, tmp / f)
    return tmp


def _add_the_term(repo: Path) -> None:
    forces = (repo / FORCES).read_text()
    anchor = "\n\n#: The terms of Eq 1 in the order the step sums them"
    assert anchor in forces
    forces = forces.replace(anchor, TERM + anchor, 1)
    entry = '    Term("bending", "contour", ("kappa", "bending"), _bending, "Eq 5, section 4"),\n'
    assert entry in forces
    forces = forces.replace(entry, entry + '    Term("push", "contour", ("Fpush",), _push, '
                            '"docs/force_terms.md"),\n', 1)
    (repo / FORCES).write_text(forces)

    schema = (repo / SCHEMA).read_text()
    line = next(s for s in schema.splitlines(keepends=True) if s.lstrip().startswith("F0: {"))
    indent = line[:len(line) - len(line.lstrip())]
    schema = schema.replace(line, line + indent + (
        'Fpush: {type: number, minimum: 0.0, default: 0.0, x-group: model, description: '
        '"um h^-2, a constant outward push on every border cell (0 = off)"}\n'), 1)
    (repo / SCHEMA).write_text(schema)

    doc = (repo / DOC).read_text()
    row = next(s for s in doc.splitlines(keepends=True) if s.startswith("| 7 | `bending`"))
    doc = doc.replace(row, row + "| 7b | `push` | contour | a constant Fpush | `Fpush` | - |\n", 1)
    (repo / DOC).write_text(doc)


def test_a_new_force_term_is_its_function_its_schema_entry_and_its_docs_row(tmp_path):
    repo = _copy(tmp_path / "repo")
    before = _hashes(repo)
    plain = _run(repo / "src")
    _add_the_term(repo)
    after = _hashes(repo)
    touched = sorted(f for f in set(before) | set(after) if before.get(f) != after.get(f))
    assert touched == sorted([DOC, FORCES, SCHEMA]), touched

    runs = _run(repo / "src")
    # the term at its default (0) and set to 0: the model's bytes without it
    assert runs["default"]["digest"] == runs["zero"]["digest"] == plain["default"]["digest"]
    # switched on, through the same overrides a config or --set gives: the sheet grows faster
    assert runs["on"]["digest"] != plain["default"]["digest"]
    assert runs["on"]["radius"] > plain["default"]["radius"] + 0.5, (runs, plain)
