"""leadercells.figures.numerics: the figure's labels and significance are arguments, not module
state."""

from __future__ import annotations

import pandas as pd
import pytest


def test_numerics_figure_labels_and_significance_are_arguments_not_module_state():
    """The figures read the durations from their table and the band from `significance` (the
    config's numerics.statistical.significance); nothing is left in module globals."""
    from scipy.stats import norm

    from leadercells.figures import numerics as nf

    table = pd.DataFrame({"part": ["pathwise", "statistical"], "hours": [1.0, 16.0]})
    assert nf._durations(table) == nf.Labels("1 h", "16 h")
    assert nf._durations(None) == nf.Labels()
    s = pd.DataFrame(columns=["stat_error_a", "stat_error_b", "stat_error_max"])
    assert nf._zcrit(s, 0.05) == pytest.approx(norm.ppf(1 - 0.05 / 4))
    assert nf._zcrit(s, 0.01) == pytest.approx(norm.ppf(1 - 0.01 / 4))
    assert not any(name in vars(nf) for name in ("_WINDOW", "_HOURS"))
