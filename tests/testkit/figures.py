"""Hand-built inputs of the figures' tests (tests/figures/): summary and stats tables shaped like
the measurement layer's, tiny run Datasets following docs/netcdf.md, and checks of written files."""
from __future__ import annotations

import itertools
import os

import numpy as np
import pandas as pd
import pytest
from matplotlib.text import Text
from PIL import Image

from leadercells.figures import boxplot

SUBSTRATES = ["9.4kPa", "21kPa", "33kPa"]


MEASUREMENTS = list(boxplot.DEFAULT_MEASUREMENTS)


# --------------------------------------------------------------------------- hand-built inputs
def make_summary(experiment, group, levels, n_seeds=3, seed=0):
    rng = np.random.default_rng(seed)
    rows = []
    for i, level in enumerate(levels):
        for s in range(n_seeds):
            row = {"experiment": experiment, "seed": s,
                   "substrate": level if group == "substrate" else "33kPa"}
            if group != "substrate":
                row[group] = level
            row.update(leader_pct_border=5 + i + rng.normal(0, 1), leader_pct_all=1.0,
                       normalised_area=1.5 + 0.2 * i + rng.normal(0, 0.02), area_um2=1e5,
                       radial_velocity=8 + 2 * i + rng.normal(0, 0.5),
                       piv_velocity=12 + 2 * i + rng.normal(0, 0.5),
                       n_cells=500 + 40 * i + int(rng.integers(0, 5)), n_detached=0,
                       detached_pct=0.1 * i + abs(rng.normal(0, 0.05)), n_border=100,
                       n_leaders=5, time_h=16.0)
            rows.append(row)
    return pd.DataFrame(rows)


def make_stats(summary, group, nan_anova_for=()):
    """A stats table in the leadercells.stats layout (values need not be right, only well formed)."""
    levels = list(dict.fromkeys(summary[group]))
    pairs = list(itertools.combinations(levels, 2))
    rows = []
    for m in MEASUREMENTS:
        nan = m in nan_anova_for
        rows.append(dict(measurement=m, test="anova", group_a=np.nan, group_b=np.nan,
                         statistic=np.nan if nan else 12.3, df=f"{len(levels) - 1}, 6",
                         p=np.nan if nan else 0.004, p_bonferroni=np.nan, significant=False,
                         note="fewer than two finite values per level" if nan else ""))
        for k, (a, b) in enumerate(pairs):
            pb = 0.01 if k == 0 else 0.6
            rows.append(dict(measurement=m, test="pairwise", group_a=a, group_b=b,
                             statistic=3.0, df=4.0, p=pb / len(pairs), p_bonferroni=pb,
                             significant=pb < 0.05, note=""))
    return pd.DataFrame(rows)


def assert_figure(png, pdf=None):
    assert os.path.getsize(png) > 10_000
    with Image.open(png) as im:
        dpi = im.info["dpi"]
        assert im.format == "PNG"
    assert dpi == pytest.approx((200, 200), abs=0.5)
    if pdf is not None:
        with open(pdf, "rb") as fh:
            assert fh.read(5) == b"%PDF-"
        assert os.path.getsize(pdf) > 5_000
    leftovers = [f for f in os.listdir(os.path.dirname(png)) if ".tmp" in f]
    assert not leftovers, leftovers


def texts(fig) -> list[str]:
    return [t.get_text() for t in fig.findobj(Text)]


def is_png(path) -> bool:
    data = open(path, "rb").read()
    return len(data) > 1000 and data[:8] == b"\x89PNG\r\n\x1a\n"


def is_pdf(path) -> bool:
    return open(path, "rb").read()[:5] == b"%PDF-"


def capture_figures(monkeypatch) -> list:
    """The figures handed to ``figures.style.save_figure`` from now on (it still writes them), to
    read their titles, labels and drawn arrays after the call."""
    from leadercells.figures import style

    figs, save = [], style.save_figure

    def spy(fig, *a, **kw):
        figs.append(fig)
        return save(fig, *a, **kw)
    monkeypatch.setattr(style, "save_figure", spy)
    return figs
