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
from collections.abc import Sequence

import numpy as np

#: spawn-key tags: the first entry of the spawn key of each analysis stream
CONTROLS = 1         # the event controls (measure.events.controls)
BOOTSTRAP = 2        # the bootstrap over runs (measure.stats)
SEED_SETS = 3        # the resampled seed sets of the robustness study (measure.robustness)
LEADERS = 7          # the bootstrap weights of the leaders study, per horizon (leaders)
REPLAY = 8           # the replay ensembles' streams, per (run, frame, replica) (leaders.replays)
CEILING = 9          # the bootstrap weights of the replay ceiling, per horizon (leaders.ceiling)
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


# ---- the generators' positions: what a checkpoint stores to continue a run -------------------

#: the words of a PCG64 generator's position (``generator_words``)
STATE_WORDS = ("state_high", "state_low", "inc_high", "inc_low", "has_uint32", "uinteger")
_LOW = (1 << 64) - 1


def generator_words(gen: np.random.Generator) -> np.ndarray:
    """(6,) uint64: the exact position of a PCG64 generator (``bit_generator.state``: the 128-bit
    state and increment as high and low words, the cached 32-bit half), ``STATE_WORDS``."""
    s = gen.bit_generator.state
    if s["bit_generator"] != "PCG64":
        raise TypeError(f"generator_words: expected a PCG64 generator, got {s['bit_generator']}")
    st, inc = int(s["state"]["state"]), int(s["state"]["inc"])
    return np.array([st >> 64, st & _LOW, inc >> 64, inc & _LOW, int(s["has_uint32"]),
                     int(s["uinteger"])], dtype=np.uint64)


def generator_from_words(words) -> np.random.Generator:
    """The PCG64 generator at the position ``generator_words`` recorded (draws continue exactly)."""
    w = [int(v) for v in np.asarray(words, dtype=np.uint64)]
    bg = np.random.PCG64()
    bg.state = {"bit_generator": "PCG64", "state": {"state": (w[0] << 64) | w[1],
                                                    "inc": (w[2] << 64) | w[3]},
                "has_uint32": w[4], "uinteger": w[5]}
    return np.random.Generator(bg)


# ---- replay ensembles: fresh streams keyed by (run, frame, replica) ------------------------------

def replay_keys(seed: int, substrate: str, stream: int, step: int, replica: int) -> np.ndarray:
    """(4,) uint64: two 128-bit Philox keys (OU noise, division) of replica ``replica`` of the run
    (seed, substrate, stream) restarted at step ``step``: ``SeedSequence(seed, spawn_key=(REPLAY,
    crc32 of substrate, stream, step, replica))``; no two (run, frame, replica) share a key."""
    ss = np.random.SeedSequence(int(seed), spawn_key=(REPLAY, name_number(substrate), int(stream),
                                                      int(step), int(replica)))
    return ss.generate_state(4, dtype=np.uint64)


def _block(key: np.ndarray, step: int, part: int) -> np.random.Generator:
    """The Philox generator of one step: counter (0, step, part, 0) under ``key`` (2,) uint64.
    Each block is a stream of its own (Philox counters), so step k's draws never depend on how
    many numbers earlier steps drew."""
    return np.random.Generator(np.random.Philox(key=key, counter=[0, int(step), int(part), 0]))


class ReplayStreams:
    """The random input of one replica, drawn per (replica, step, cell id).

    The OU increments of step k for the cells ``ids`` are rows ``ids`` of a block of standard
    normals (one row per id 0 .. max id) drawn from a Philox counter block of its own for step k:
    a cell's noise depends on (replica, step, id) alone, not on how many cells live or in which
    row they sit. So two arms of an intervention started from one state with the same replica
    keep the same noise for every cell they share, after their divisions have made their rows
    and cell counts differ. The division clock (Eq 7's uniforms) is drawn the same way per
    (replica, step, id); the directions of the divisions and the daughters' sector angles come,
    in the order of the dividing rows, from a second block of the step.
    """

    def __init__(self, keys: np.ndarray):
        keys = np.asarray(keys, dtype=np.uint64)
        self.noise_key, self.division_key = keys[:2], keys[2:4]

    def normals(self, step: int, ids: np.ndarray) -> np.ndarray:
        """(N, 2) standard normals of step ``step`` for the cells ``ids`` (N,)."""
        if len(ids) == 0:
            return np.empty((0, 2))
        return _block(self.noise_key, step, 0).standard_normal((int(ids.max()) + 1, 2))[ids]

    def division(self, step: int, ids: np.ndarray) -> _IdDivision:
        """The division 'generator' of step ``step`` for the cells ``ids`` (what
        ``model.division`` draws from: ``random(n)`` per id, ``uniform`` in row order)."""
        return _IdDivision(self.division_key, step, ids)


class _IdDivision:
    """Duck-types the two Generator calls of ``model.division``: ``random(n)`` gives each of the
    n living cells the uniform of its id; ``uniform(low, high, size)`` continues a second block."""

    def __init__(self, key, step, ids):
        self._key, self._step, self._ids = key, step, np.asarray(ids)
        self._seq = None

    def random(self, n: int) -> np.ndarray:
        if n != len(self._ids):
            raise ValueError(f"replay division: {n} draws asked for {len(self._ids)} cells")
        if n == 0:
            return np.empty(0)
        return _block(self._key, self._step, 0).random(int(self._ids.max()) + 1)[self._ids]

    def uniform(self, low: float, high: float, size: int) -> np.ndarray:
        if self._seq is None:
            self._seq = _block(self._key, self._step, 1)
        return self._seq.uniform(low, high, size)
