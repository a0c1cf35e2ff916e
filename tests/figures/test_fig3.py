"""Fig. 3 (leadercells.figures.fig3): the same tables give the same bytes."""
from __future__ import annotations

import numpy as np
from testkit.figures import SUBSTRATES, make_stats, make_summary

from leadercells.figures import fig3


def test_the_same_tables_give_the_same_figure_bytes(tmp_path):
    """Seed points are jittered by a seeded generator and PDFs carry no date: a figure repeats
    bit for bit (matplotlib's global random state is stirred in between)."""
    subs = make_summary("substrates", "substrate", SUBSTRATES)
    stats = make_stats(subs, "substrate")
    out = []
    for k in range(2):
        np.random.seed(k)
        png, pdf = tmp_path / f"fig3_{k}.png", tmp_path / f"fig3_{k}.pdf"
        fig3.make(subs, stats, str(png), str(pdf))
        out.append((png.read_bytes(), pdf.read_bytes()))
    assert out[0] == out[1]
