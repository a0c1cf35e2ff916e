"""The project stands on its own: no file points outside the repository, and docs/model.md states
the model the code runs (every equation, every knob, Tables 1 and 2 as the config holds them).
The README starts with the two newcomer commands, its picture and links exist, and its sweep
example is a valid experiment block."""

import re
import subprocess
from pathlib import Path

import pytest

from leadercells.claims.definitions import CLAIMS, CLAIMS_DOC, documented
from leadercells.config.params import MODEL_KEYS, SUBSTRATE_KEYS, default_config

ROOT = next(p for p in Path(__file__).resolve().parents if (p / "pyproject.toml").is_file())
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


def test_every_claim_has_its_line_in_the_claims_document():
    """One line per defined claim in the claims' document (claims.definitions.CLAIMS_DOC, the
    table "claim | as worded | strict"), and no line for a claim that is not defined."""
    lines = documented((ROOT / CLAIMS_DOC).read_text())
    assert sorted(lines) == sorted(CLAIMS), (sorted(lines), sorted(CLAIMS))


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


README = (ROOT / "README.md").read_text()


def test_readme_starts_with_the_two_commands():
    first = [line.strip() for line in README.splitlines()[:6]]
    assert any(line.startswith("pip install -e . && snakemake --cores 2") for line in first), first
    assert any(line.startswith('pip install -e ".[test]" && pytest') for line in first), first


def test_readme_picture_and_links_exist():
    targets = re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", README)
    assert "docs/figures/sheet_16h.png" in targets
    missing = [t for t in targets if not t.startswith("http") and not (ROOT / t).exists()]
    assert not missing, missing


def test_readme_sweep_example_is_a_valid_experiment_block():
    """The YAML of "Adding a sweep", added to the shipped config, passes the schema and the
    package's checks and plans its runs: 3 levels x 6 seeds."""
    import copy

    import yaml

    from leadercells.planning.experiments import experiment_runs
    from leadercells.planning.validation import validate_experiments

    blocks = re.findall(r"^```yaml\n(.*?)^```$", README, re.M | re.S)
    assert len(blocks) == 1
    extra = yaml.safe_load(blocks[0])
    (name, block), = extra["experiments"].items()
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    merged = copy.deepcopy(config)
    merged["experiments"].update(extra["experiments"])
    validate_experiments(merged, schema=ROOT / "workflow" / "schemas" / "config.schema.yaml")
    runs = experiment_runs(merged, name)
    assert len(runs) == len(block["grid"]["beta"]) * block["seeds"] == 18
    assert f"adds {len(runs)} runs and `results/{name}/" in README


@pytest.mark.parametrize("common", [False, True])
def test_report_landing_text_says_each_experiments_design_as_stats_csv_does(common):
    """workflow/report/workflow.rst, rendered as `snakemake --report` does (Jinja over the
    config), names each experiment's design with the words of stats.csv's column `design`."""
    import copy
    import types

    import jinja2
    import yaml

    from leadercells.planning.experiments import stats_block
    from leadercells.stats import BLOCKED, INDEPENDENT

    config = copy.deepcopy(yaml.safe_load((ROOT / "config" / "config.yaml").read_text()))
    config["experiments"]["fcable_sweep"]["common_random_numbers"] = common
    text = jinja2.Template((ROOT / "workflow" / "report" / "workflow.rst").read_text()).render(
        snakemake=types.SimpleNamespace(config=config))
    assert "one-way ANOVA" in text
    for name in config["experiments"]:
        design = BLOCKED if stats_block(config, name) else INDEPENDENT
        assert f"``{name}`` {design}" in text, name
    assert ("``fcable_sweep`` blocked by seed" in text) == common
