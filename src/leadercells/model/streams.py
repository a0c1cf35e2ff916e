"""Every random stream of the project, in one place: how a name becomes a stream number, and the
spawn-key tags that keep the generators of different uses apart.

A run's generators are keyed by (seed, substrate, stream) (``run_generators``: seeding, noise and
division). The stream is 0 unless a name asks for its own (``point_stream``: a grid point of an
experiment; ``named_stream``: a numerics setting). Every other draw of the analysis starts from
``SeedSequence(seed, spawn_key=(TAG, ...))`` with a tag of its own below, so no two uses share
numbers. Units: none; the numbers are numpy ``SeedSequence`` entropy and spawn keys.
"""

from __future__ import annotations

import zlib
from typing import Sequence

import numpy as np

#: spawn-key tags: the first entry of the spawn key of each analysis stream
CONTROLS = 1         # the event controls (measure.events.controls)
BOOTSTRAP = 2        # the bootstrap over runs (measure.stats)
SEED_SETS = 3        # the resampled seed sets of the robustness study (measure.robustness)
LEADERS = 7          # the bootstrap weights of the leaders study, per horizon (leaders)
#: the stream of the numerics study's pathwise noise, beside the simulator's (substrate, stream)
NUMERICS_NOISE = 1000


def name_number(text: str) -> int:
    """The CRC-32 of ``text`` (UTF-8): how a name enters a seed or a spawn key."""
    return zlib.crc32(str(text).encode())


def run_seed_sequence(seed: int, substrate: str, stream: int = 0) -> np.random.SeedSequence:
    """The root of a run's generators: ``SeedSequence(seed, spawn_key=(crc32 of substrate,
    stream))``; runs that differ in seed, substrate or stream never share numbers."""
    return np.random.SeedSequence(entropy=int(seed),
                                  spawn_key=(name_number(substrate), int(stream)))


def run_generators(seed: int, substrate: str, stream: int = 0) -> dict[str, np.random.Generator]:
    """Independent generators for seeding, noise and division, keyed by (seed, substrate, stream)."""
    seeding, noise, division = run_seed_sequence(seed, substrate, stream).spawn(3)
    return {"seeding": np.random.default_rng(seeding), "noise": np.random.default_rng(noise),
            "division": np.random.default_rng(division)}


def point_stream(levels: Sequence[tuple[str, str]]) -> int:
    """The stream of an experiment's grid point: the CRC-32 of its ``key=level`` pairs (levels as
    in file names) sorted by key and joined by commas, e.g. 'Fcable=800,Fmax=2100'."""
    return name_number(",".join(f"{k}={v}" for k, v in sorted(levels)))


def named_stream(name: str) -> int:
    """A stream of its own for a named setting: 1 + CRC-32 of ``name`` mod 2^30 (never 0, the
    stream of a plain run)."""
    return 1 + name_number(name) % (2 ** 30)


def tagged_rng(seed: int, *key: int) -> np.random.Generator:
    """``default_rng(SeedSequence(seed, spawn_key=key))``: an analysis stream, ``key`` starting
    with one of the tags above."""
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=tuple(key)))


def sampler_seed(*key: int) -> int:
    """A 32-bit seed for a third-party sampler (optuna) from integer keys: the first word of
    ``SeedSequence(list(key))``."""
    return int(np.random.SeedSequence(list(key)).generate_state(1)[0])
