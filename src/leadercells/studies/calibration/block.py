"""What the calibration's modules share, below them all so that none imports another upward: the
config's calibration block, the study's storage, the number check of its values and a trials-table
row's parameter values."""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd

__all__ = ["NOT_VALUES", "calibration_block", "is_number", "row_values", "storage_path"]

#: the trials-table columns named <parameter>@<substrate> that are not parameter values
NOT_VALUES = ("x_", "margin_", "estimate_", "term_")


def calibration_block(config: Mapping) -> Mapping:
    return config["calibration"]


def storage_path(config: Mapping) -> str:
    """The study's optuna storage: `calibration.storage`, a journal file under results/ by
    default."""
    return calibration_block(config).get("storage", "results/calibration/study.journal")


def is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def row_values(row: pd.Series) -> dict:
    """substrate -> {parameter: value} of a trials-table row."""
    out: dict = {}
    for col, v in row.items():
        if isinstance(col, str) and "@" in col and not col.startswith(NOT_VALUES) and pd.notna(v):
            p, sub = col.split("@", 1)
            out.setdefault(sub, {})[p] = float(v)
    return out
