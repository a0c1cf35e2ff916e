"""Fig. 7: the divergence of the velocity field with velocity arrows around division sites, 60, 30
and 15 min before and 5 min after the division, per substrate (paper Fig. 7): one example division,
the average over all divisions, and the average over control cells that do not divide within 1 h,
matched on the model's density (docs/events.md).
"""

from __future__ import annotations

from . import eventmaps

SPEC = eventmaps.MapSpec(
    event="division", quantity="divergence", lags=(-60.0, -30.0, -15.0, 5.0),
    label="divergence ∇·v (1/h)", centre=0.0, arrows=True, summary="divergence_cells",
    noun="divisions",
    title="Fig. 7 (reproduction): divergence and velocity around division sites",
    claim="Paper (claim 9): around a division, a small negative divergence before it and a large "
          "positive one just after. Arrows: PIV velocity (µm/h) in the event frame. Δ: event minus "
          "density-matched control, grid-free divergence of the cells within 30 µm of the site, "
          "95 % interval from a bootstrap over runs.",
)


def make(maps_nc, out_png, out_pdf, events_csv=None) -> list[str]:
    """Write Fig. 7 (PNG and PDF, atomically); arguments as for :func:`fig6.make`."""
    return eventmaps.make(maps_nc, SPEC, out_png, out_pdf, events_csv)
