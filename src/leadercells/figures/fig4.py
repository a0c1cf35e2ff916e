"""Fig. 4: velocities 50-100 um behind the border (a) and cell counts (b) at 16 h per substrate
(paper Fig. 4).

Model: boxes and points over seeds (black); experiment: red markers from config/reference.yaml
(none are transcribed by default, so the panels print the paper's claims 3 and 4 instead).
"""

from __future__ import annotations

from ..measure import reference as refs
from . import boxplot, style


def make(summary_csv, stats_csv, out_png, out_pdf, reference=None) -> list[str]:
    """Write Fig. 4 (PNG at 200 dpi and PDF, atomically); returns the written paths.

    (a) radial velocity and PIV speed in the 50-100 um band, (b) cell count, all at 16 h.
    Arguments as for :func:`leadercells.figures.fig3.make`.
    """
    ref = refs.as_reference(reference)
    summary, stats = style.read_table(summary_csv), style.read_table(stats_csv)
    df, order = boxplot.prepare(summary, "substrate")
    with style.style():
        fig = style.new_figure((13.0, 5.2))
        sub_a, sub_b = fig.subfigures(1, 2, width_ratios=[2, 1.05])
        ax_r, ax_p = sub_a.subplots(1, 2)
        ax_n = sub_b.subplots(1, 1)
        drawn = boxplot.substrate_panels(
            [(ax_r, "radial_velocity"), (ax_p, "piv_velocity"), (ax_n, "n_cells")],
            df, stats, order, ref)
        sub_a.suptitle("a   velocities 50-100 µm behind the border at 16 h", x=0.02, ha="left",
                       fontweight="bold")
        sub_b.suptitle("b   cell count at 16 h", x=0.02, ha="left", fontweight="bold")
        boxplot.figure_legend(fig, "marker" if drawn else None)
        dt = style.time_step_label(summary)
        fig.suptitle("Fig. 4 (reproduction): velocities and cell counts per substrate"
                     + (f" ({dt})" if dt else ""))
        return style.save_figure(fig, out_png, out_pdf)
