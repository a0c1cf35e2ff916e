"""The result tables of the documents are generated from the results, and checked against them."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from leadercells import reporting as R

ROOT = next(p for p in Path(__file__).resolve().parents if (p / "pyproject.toml").is_file())
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def test_update_rewrites_only_the_marked_blocks_and_stale_names_them():
    doc = ("intro\n<!-- begin generated: a (python -m leadercells.reporting) -->\nold a\n"
           "<!-- end generated: a -->\nmiddle | kept |\n<!-- begin generated: b -->\nold b\n"
           "<!-- end generated: b -->\nend\n")
    tables = {"a": "| new | a |\n"}
    assert R.stale(doc, tables) == ["a"]
    new = R.update(doc, tables)
    assert "| new | a |" in new and "old a" not in new and "old b" in new
    assert new.startswith("intro\n<!-- begin generated: a (python") and new.endswith("end\n")
    assert R.stale(new, tables) == [] and R.blocks(new)["a"] == "| new | a |\n"
    assert R.update(new, tables) == new


def test_the_command_line_checks_and_writes(tmp_path):
    (tmp_path / "substrates").mkdir()
    pd.DataFrame({"substrate": ["21kPa", "21kPa"], "n_cells": [600, 620]}).to_csv(
        tmp_path / "substrates" / "summary.csv", index=False)
    doc = tmp_path / "doc.md"
    doc.write_text("<!-- begin generated: summary -->\nstale\n<!-- end generated: summary -->\n")
    assert R.main(["--results", str(tmp_path), "--check", str(doc)]) == 1
    assert R.main(["--results", str(tmp_path), str(doc)]) == 0
    assert R.main(["--results", str(tmp_path), "--check", str(doc)]) == 0
    assert "| 21 kPa | 2 | 610 +- 14 |" in doc.read_text()


def test_every_document_has_its_generated_blocks():
    names = set()
    for doc in DOCS:
        names |= set(R.blocks(doc.read_text()))
    assert {"summary", "claims", "claims-short", "claims-detail", "matched-controls",
            "control-balance", "robustness", "robustness-detail", "heldout-calibrated",
            "calibration-moves", "calibration-search", "calibration-race", "calibration-winner",
            "calibration-curse", "calibration-cost", "heldout-ledger", "heldout-final"} <= names
    # the short ones: the default run, and the shipped set's final held-out look
    assert set(R.blocks((ROOT / "README.md").read_text())) == {"claims-short", "claims-final-short"}
    assert names <= set(R.SECTIONS)


def test_no_table_in_the_documents_disagrees_with_the_results_of_this_checkout():
    """Every generated block of README.md and the docs equals the table made from results/ (when
    the checkout has the results: run the pipeline, then python -m leadercells.reporting)."""
    tables = R.sections(ROOT / "results")
    if not tables:
        pytest.skip("no results/ in this checkout (snakemake --cores 2 makes them)")
    stale = [f"{doc.relative_to(ROOT)}: {name}" for doc in DOCS
             for name in R.stale(doc.read_text(), tables)]
    assert not stale, f"stale tables (python -m leadercells.reporting README.md docs/*.md): {stale}"


def test_a_claims_block_with_six_seed_shares_is_judged_on_the_rest_by_a_run_without_them():
    """The default run alone makes the claims table without the robustness run's shares: a
    document carrying them is stale only if a verdict, p or note differs."""
    base = pd.DataFrame({"claim": [1, 2], "paper": ["a", "b"], "verdict": ["partly", "reproduced"],
                         "p": [0.05, 0.9], "verdict_strict": ["not reproduced", "reproduced"],
                         "p_strict": [1.0, 0.9], "verdict_unmatched": [np.nan, np.nan],
                         "note": [np.nan, "x"]})
    six = base.assign(six_seeds=[0.55, 1.0], six_seeds_strict=[0.9, 0.97], robustness_run="r")
    doc = ("<!-- begin generated: claims -->\n" + R.claims_markdown(six)
           + "\n<!-- end generated: claims -->\n")
    assert R.without_six_seeds(R.claims_markdown(six) + "\n") == R.claims_markdown(base) + "\n"
    assert R.stale(doc, {"claims": R.claims_markdown(base) + "\n"}) == []
    flipped = base.assign(verdict=["reproduced", "reproduced"])
    assert R.stale(doc, {"claims": R.claims_markdown(flipped) + "\n"}) == ["claims"]
    other_shares = R.claims_markdown(six.assign(six_seeds=[0.5, 1.0])) + "\n"
    assert R.stale(doc, {"claims": other_shares}) == ["claims"]   # with shares, shares count


