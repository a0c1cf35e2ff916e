"""The result tables of the documents are generated from the results, and checked against them."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from leadercells import reporting as R

ROOT = Path(__file__).resolve().parents[1]
DOCS = [ROOT / "README.md", ROOT / "docs" / "reproduction.md", ROOT / "docs" / "events.md"]


def test_summary_table_is_mean_and_sd_over_runs():
    subs = pd.DataFrame({"substrate": ["9.4kPa"] * 3 + ["33kPa"] * 2,
                         "leader_pct_border": [1.0, 2.0, 3.0, 10.0, 12.0],
                         "n_cells": [100, 110, 120, 300, 310]})
    md = R.summary_markdown(subs).splitlines()
    assert md[0] == "| substrate | runs | leaders (% of border) | cells |"
    assert md[2] == "| 9.4 kPa | 3 | 2.0 +- 1.0 | 110 +- 10 |"
    assert md[3] == "| 33 kPa | 2 | 11.0 +- 1.4 | 305 +- 7 |"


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
    assert {"summary", "claims", "claims-detail", "matched-controls", "control-balance"} <= names
    assert names <= set(R.SECTIONS)


def test_no_table_in_the_documents_disagrees_with_the_results_of_this_checkout():
    """Every generated block of README.md and the docs equals the table made from results/ (when
    the checkout has the results: run the pipeline, then python -m leadercells.reporting)."""
    tables = R.sections(ROOT / "results")
    if not tables:
        pytest.skip("no results/ in this checkout (snakemake --cores 2 makes them)")
    stale = [f"{doc.relative_to(ROOT)}: {name}" for doc in DOCS
             for name in R.stale(doc.read_text(), tables)]
    assert not stale, ("stale tables (python -m leadercells.reporting README.md docs/reproduction.md "
                       f"docs/events.md): {stale}")


def test_matched_controls_table_reads_events_csv():
    rows = []
    for ctrl, c_mean in (("matched", 0.30), ("control", 0.25)):
        rows.append(dict(substrate="21kPa", event="onset", lag_min=-120.0, quantity="order_100um",
                         controls=ctrl, event_mean=0.34, control_mean=c_mean,
                         difference=0.34 - c_mean, ci_low=0.01, ci_high=0.08, n_events=104,
                         n_controls=312, n_runs=6, event_negative_pct=9.6, control_negative_pct=10.0))
    md = R.matched_markdown(pd.DataFrame(rows)).splitlines()
    assert len(md) == 3
    cells = [c.strip() for c in md[2].split("|")[1:-1]]
    assert cells[:5] == ["8: order within 100 um", "21kPa", "-120", "0.34", "0.3"]
    assert cells[5].startswith("+0.04 [") and cells[6] == "0.25" and cells[8] == "104"
    assert np.isclose(float(cells[7].split()[0]), 0.09)
