"""The random streams and the Ornstein-Uhlenbeck noise of Eq 4 (docs/model.md section 3).

Every random number of a run comes from three independent generators keyed by
(seed, substrate, stream) (`rng_streams`): seeding, noise (the OU increments) and division
(Eq 7's clock and the division directions). The same key gives the same bytes.
"""

from __future__ import annotations

import numpy as np

from .streams import run_generators


def rng_streams(seed: int, substrate: str, stream: int = 0) -> dict[str, np.random.Generator]:
    """Independent generators for seeding, noise and division, keyed by (seed, substrate, stream)
    (``leadercells.model.streams.run_generators``)."""
    return run_generators(seed, substrate, stream)


def ou_update(eta: np.ndarray, dt: float, tau: float, xi: np.ndarray) -> np.ndarray:
    """Exact step of tau d eta = -eta dt + dW (Eq 4): stationary variance 1/(2 tau) per component.

    eta <- eta exp(-dt/tau) + sqrt((1 - exp(-2 dt/tau)) / (2 tau)) xi, xi ~ N(0, 1).
    eta, xi: (N, 2), eta in h^-1/2; dt, tau in h.
    """
    decay = np.exp(-dt / tau)
    return eta * decay + np.sqrt(-np.expm1(-2.0 * dt / tau) / (2.0 * tau)) * xi


def coarse_noise(xi_fine: np.ndarray, m: int, dt_fine: float, tau: float) -> np.ndarray:
    """OU increments of a run with step m dt_fine that reproduce the fine run's eta path.

    xi_fine: (K m, N, 2) standard normals of the fine steps. The exact OU update over m fine steps
    is eta d^m + sum_k d^(m-1-k) k_f xi_k (d = exp(-dt_fine/tau)); dividing the sum by the coarse
    kick k_c gives a standard normal xi_c, so both runs see eta at the same times identically.
    Returns (K, N, 2).
    """
    K = xi_fine.shape[0] // m
    d = np.exp(-dt_fine / tau)
    k_f = np.sqrt(-np.expm1(-2.0 * dt_fine / tau) / (2.0 * tau))
    k_c = np.sqrt(-np.expm1(-2.0 * m * dt_fine / tau) / (2.0 * tau))
    w = d ** (m - 1 - np.arange(m)) * k_f / k_c
    blocks = xi_fine[:K * m].reshape(K, m, *xi_fine.shape[1:])
    return np.tensordot(w, blocks, axes=([0], [1]))
