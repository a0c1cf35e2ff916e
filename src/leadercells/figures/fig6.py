"""Fig. 6: the order parameter v_hat . r_hat around future leaders, 120, 60, 30 and 15 min before
onset, per substrate (paper Fig. 6): one representative future leader (magenta, 100 um circle),
the map averaged over all onsets of the substrate, and the average over the control border cells
(matched on curvature and distance from the centre at -120 min, docs/events.md).
"""

from __future__ import annotations

from . import eventmaps

SPEC = eventmaps.MapSpec(
    event="onset", quantity="order", lags=(-120.0, -60.0, -30.0, -15.0),
    label="order parameter v̂·r̂ (1)", clim=(-1.0, 1.0), summary="order_100um", noun="onsets",
    title="Fig. 6 (reproduction): order parameter around future leaders before onset",
    claim="Paper (claim 8): followers within 100 µm are ordered (v̂·r̂ near 1) up to 120 min before a "
          "leader emerges, most on 33 kPa, least on 9.4 kPa; the interior less ordered than the edge. "
          "Δ: event minus matched-control mean within 100 µm, 95 % interval from a bootstrap over runs.",
)


def make(maps_nc, out_png, out_pdf, events_csv=None) -> list[str]:
    """Write Fig. 6 (PNG and PDF, atomically) from the event maps (path or Dataset) and, if
    given, the event table (results/figures/events.csv) for the differences; returns the paths."""
    return eventmaps.make(maps_nc, SPEC, out_png, out_pdf, events_csv)
