"""Outlines of sheets for the finger measure and the front (um): a noisy circle, a polar curve, a
protrusion's length."""

import numpy as np


def noisy_circle(R=250.0, n=90, noise=0.0, seed=0):
    """(n, 2) um: a circle of radius R, each point moved by Gaussian noise of sd `noise` um."""
    th = 2 * np.pi * np.arange(n) / n
    xy = R * np.stack([np.cos(th), np.sin(th)], axis=1)
    return xy + np.random.default_rng(seed).normal(0.0, noise, xy.shape)


def polar(r_of_theta, n=720):
    """(n, 2) um: the closed curve r(theta) at n angles evenly spaced."""
    th = 2 * np.pi * np.arange(n) / n
    r = r_of_theta(th)
    return np.stack([r * np.cos(th), r * np.sin(th)], axis=1)


def length(p):
    """A protrusion's length (um)."""
    return p["L"]
