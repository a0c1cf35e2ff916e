"""How the documents' tables write a value: a number by its format spec (empty where missing or
not finite), a share as a whole percentage, a verdict in one word. The format spec of each
observable: ``measure.metadata``."""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = ["SHORT_VERDICT", "format_share", "format_value"]

#: A verdict in one word, for the wide tables.
SHORT_VERDICT = {"reproduced": "yes", "partly": "partly", "not reproduced": "no",
                 "not testable": "n/t"}


def format_value(v, f: str) -> str:
    """v by the format spec f; '' for None or a float that is not finite."""
    return "" if v is None or (isinstance(v, float) and not np.isfinite(v)) else format(v, f)


def format_share(v) -> str:
    """A share (0-1) as a whole percentage, '42 %'; '' where missing."""
    return "" if pd.isna(v) else f"{100 * float(v):.0f} %"
