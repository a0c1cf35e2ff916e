"""The frames a run records for the measurements at analysis.measure_time: 0, the PIV frame
measure_time - piv_interval, measure_time, and the run's last frame (times in h)."""

from __future__ import annotations


def record_frames(hours: float, measure_time: float, piv_interval: float,
                  dt: float | None = None) -> list[float]:
    """[0, t - piv_interval, t] plus ``hours`` if the run goes on past t = ``measure_time`` (h).

    With ``dt`` (h), the PIV frame is put on the run's time grid (the nearest multiple of dt), so
    that a run whose dt does not divide piv_interval still records a frame it steps on.
    """
    t = float(measure_time)
    piv = t - float(piv_interval)
    if dt is not None:
        piv = round(piv / dt) * dt
    frames = [0.0, piv, t]
    if hours > t:
        frames.append(float(hours))
    return frames
