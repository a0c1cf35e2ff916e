"""Fig. 3: leader cells and normalised monolayer area at 16 h per substrate (paper Fig. 3).

Model: boxes and points over seeds (black); experiment: red markers from config/reference.yaml
(none are transcribed by default, so the panels print the paper's claims 1 and 2 instead).
"""

from __future__ import annotations

from ..measure import reference as refs
from . import boxplot, style

PANELS = (("a", "leader_pct_border"), ("b", "normalised_area"))


def make(summary_csv, stats_csv, out_png, out_pdf, reference=None) -> list[str]:
    """Write Fig. 3 (PNG at 200 dpi and PDF, atomically); returns the written paths.

    summary_csv / stats_csv: the 'substrates' experiment's summary and stats tables (paths or
    DataFrames). reference: None (the shipped defaults), a reference.yaml path, or its dict.
    """
    ref = refs.as_reference(reference)
    summary, stats = style.read_table(summary_csv), style.read_table(stats_csv)
    df, order = boxplot.prepare(summary, "substrate")
    with style.style():
        fig = style.new_figure((9.0, 5.0))
        axes = fig.subplots(1, len(PANELS))
        drawn = boxplot.substrate_panels([(ax, m) for ax, (_, m) in zip(axes, PANELS)],
                                         df, stats, order, ref)
        for ax, (label, _) in zip(axes, PANELS):
            style.panel_label(ax, label)
        boxplot.figure_legend(fig, "marker" if drawn else None)
        dt = style.time_step_label(summary)
        fig.suptitle("Fig. 3 (reproduction): leader cells and monolayer area at 16 h per substrate"
                     + (f" ({dt})" if dt else ""))
        return style.save_figure(fig, out_png, out_pdf)
