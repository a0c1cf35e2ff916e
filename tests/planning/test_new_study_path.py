"""The new-study path, tried as a new user would in a copy of the repository: a study is its
module (src/leadercells/studies/<name>.py), its rule file (workflow/rules/<name>.smk, included by
the Snakefile's glob, calling its own validation) and its schema block (a top-level property of
src/leadercells/data/config.schema.yaml, whose `x-results:` reserves its results/ folder); its
settings go in config/config.yaml. Nothing else is edited: not the Snakefile, not TOP_KEYS, not
RESERVED_NAMES. The copy plans the study's target (snakemake -n), runs it, loads and checks the
config, reserves the folder, and refuses a bad value of the new block by its key."""

import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

MODULE = "src/leadercells/studies/example.py"
RULES = "workflow/rules/example.smk"
SCHEMA = "src/leadercells/data/config.schema.yaml"
CONFIG = "config/config.yaml"

MODULE_TEXT = '''"""An example study: one line per substrate of its block, its Fmax times a factor."""

from __future__ import annotations

from collections.abc import Mapping

from ..config.params import resolve_params
from ..planning.schema import check_block


def validate_example(config: Mapping) -> None:
    """The `example:` block against its part of the schema; ConfigError naming the key."""
    if config.get("example") is not None:
        check_block(config["example"], "example")


def example_lines(config: Mapping) -> list[str]:
    block = config["example"]
    return [f"{s}: {block['factor'] * resolve_params(config, s).Fmax}"
            for s in block["substrates"]]
'''

RULES_TEXT = '''# The example study: snakemake --cores 1 results/example/example.txt
from leadercells.errors import ConfigError
from leadercells.studies.example import example_lines, validate_example

try:
    validate_example(config)
except ConfigError as err:
    raise WorkflowError(f"config: {err}") from None


rule example:
    output:
        "results/example/example.txt",
    log:
        "results/logs/example.log",
    params:
        block=lambda wc: config["example"],
    run:
        Path(output[0]).write_text("\\n".join(example_lines(config)) + "\\n")
        Path(log[0]).write_text("")
'''

SCHEMA_BLOCK = '''
  example:
    description: "The example study (leadercells.studies.example): snakemake --cores 1 example."
    x-results: [example]
    type: object
    additionalProperties: false
    required: [substrates, factor]
    properties:
      substrates: {type: array, minItems: 1, items: {$ref: "#/$defs/name"}}
      factor: {type: number, exclusiveMinimum: 0, description: "times Fmax"}
'''

CONFIG_BLOCK = '''
# the example study (tests/planning/test_new_study_path.py)
example:
  substrates: [9.4kPa, 33kPa]
  factor: 2
'''

CHECK = r'''
import json, sys
from leadercells import ConfigError
from leadercells.config.params import TOP_KEYS, load_config
from leadercells.planning.experiments import RESERVED_NAMES
from leadercells.planning.schema import check_schema
from leadercells.planning.validation import validate_experiments
config = load_config("config/config.yaml")
check_schema(config)
validate_experiments(config)
bad = {**config, "example": {**config["example"], "factor": -1}}
try:
    check_schema(bad)
    refused = None
except ConfigError as err:
    refused = str(err)
named = {**config, "experiments": {**config["experiments"],
                                   "example": config["experiments"]["substrates"]}}
try:
    validate_experiments(named)
    taken = None
except ConfigError as err:
    taken = str(err)
print(json.dumps({"top": "example" in TOP_KEYS, "reserved": "example" in RESERVED_NAMES,
                  "refused": refused, "taken": taken}))
'''


def _copy_repository(dest: Path) -> None:
    files = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, text=True,
                           check=True).stdout.split("\0")
    for name in filter(None, files):
        src, dst = ROOT / name, dest / name
        dst.parent.mkdir(parents=True, exist_ok=True)
        if src.is_symlink():
            os.symlink(os.readlink(src), dst)
        elif src.is_file():
            shutil.copy2(src, dst)


def _tree(root: Path) -> dict:
    return {str(p.relative_to(root)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in root.rglob("*") if p.is_file() and not p.is_symlink()
            and ".snakemake" not in p.parts and "results" not in p.parts
            and "__pycache__" not in p.parts}


def _add_the_study(repo: Path) -> None:
    (repo / MODULE).write_text(MODULE_TEXT)
    (repo / RULES).write_text(RULES_TEXT)
    schema = (repo / SCHEMA).read_text()
    assert schema.count("\n$defs:\n") == 1
    (repo / SCHEMA).write_text(schema.replace("\n$defs:\n", SCHEMA_BLOCK + "\n$defs:\n"))
    (repo / CONFIG).write_text((repo / CONFIG).read_text() + CONFIG_BLOCK)


@pytest.mark.skipif(shutil.which("snakemake") is None, reason="needs snakemake")
def test_a_new_study_touches_its_module_rule_file_schema_and_config_only(tmp_path):
    if not (ROOT / ".git").exists():
        pytest.skip("not a git checkout")
    repo = tmp_path / "repo"
    _copy_repository(repo)
    before = _tree(repo)
    _add_the_study(repo)
    after = _tree(repo)
    touched = {k for k in after if before.get(k) != after[k]} | (set(before) - set(after))
    assert touched == {MODULE, RULES, SCHEMA, CONFIG}          # 3 files of the study + its settings

    env = {**os.environ, "PYTHONPATH": str(repo / "src")}
    target = "results/example/example.txt"
    plan = subprocess.run(["snakemake", "-n", "--cores", "1", target], cwd=repo, env=env,
                          capture_output=True, text=True)
    assert plan.returncode == 0, plan.stderr[-3000:]
    assert "rule example:" in plan.stdout and re.search(r"^total +1$", plan.stdout, re.M), plan.stdout
    run = subprocess.run(["snakemake", "--cores", "1", target], cwd=repo, env=env,
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[-3000:]
    assert (repo / target).read_text() == "9.4kPa: 3200.0\n33kPa: 3800.0\n"

    checked = subprocess.run([sys.executable, "-c", CHECK], cwd=repo, env=env,
                             capture_output=True, text=True)
    assert checked.returncode == 0, checked.stderr[-3000:]
    out = json.loads(checked.stdout)
    assert out["top"] and out["reserved"]
    assert out["refused"] == "example.factor: expected a number > 0, got -1 (int)"
    assert out["taken"].startswith("experiments.example: the experiment name 'example' is taken")

    # the study's own validation runs from its rule file: a bad block stops the plan by its key
    bad = (repo / CONFIG).read_text().replace("  factor: 2\n", "  factor: 2\n  extra: 1\n")
    (repo / CONFIG).write_text(bad)
    refused = subprocess.run(["snakemake", "-n", "--cores", "1", target], cwd=repo, env=env,
                             capture_output=True, text=True)
    assert refused.returncode != 0 and "example" in refused.stderr + refused.stdout
