"""Fig. 8: the relative density rho/rho0 around future leaders, 120, 60, 30 and 15 min before
onset, per substrate (paper Fig. 8): one example future leader, the average over all onsets, and
the average over the control border cells (matched on curvature and distance from the centre at
-120 min, docs/events.md).
"""

from __future__ import annotations

from . import eventmaps

SPEC = eventmaps.MapSpec(
    event="onset", quantity="density_rel", lags=(-120.0, -60.0, -30.0, -15.0),
    label="relative density ρ/ρ0 (1)", centre=None, cmap="viridis", summary="follower_density_behind", noun="onsets",
    title="Fig. 8 (reproduction): relative density around future leaders before onset",
    claim="Paper (claim 10): the density rises behind a future leader (below the centre here) "
          "about 2 h before it emerges. Δ: event minus matched control, the followers' density in "
          "a strip 40 µm wide and 80 µm deep directly behind, 95 % interval from a bootstrap over "
          "runs.",
)


def make(maps_nc, out_png, out_pdf, events_csv=None) -> list[str]:
    """Write Fig. 8 (PNG and PDF, atomically); arguments as for :func:`fig6.make`."""
    return eventmaps.make(maps_nc, SPEC, out_png, out_pdf, events_csv)
