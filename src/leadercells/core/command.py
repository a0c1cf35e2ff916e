"""The one command line that reproduces a run, and the run file that it reproduces byte for byte.

Every Dataset of ``leadercells.simulate`` carries the attribute ``command``: the
``leadercells simulate`` call (less ``--out``) that makes the same run from any directory with the
installed package. It names the substrate, seed, hours, recorded frames, random stream and, as
``--set`` overrides, every parameter that differs from the parameters shipped with the package
(so a config edited in the checkout needs no ``--config``). ``run_file(ds)`` is what a run file
holds: the Dataset without the attributes that time the machine (``MACHINE_ATTRS``: wall time,
steps per second, the cost of each part), which differ between two runs of the same command;
the workflow and the command line both write it, so a rerun gives the same bytes.

The run of an experiment by its grid point and seed (``leadercells simulate --experiment E
--point KEY=VALUE --seed S``) is ``leadercells.planning.experiments.experiment_run``.
"""

from __future__ import annotations

import shlex
from collections.abc import Sequence
from typing import Any

from ..config.levels import format_level
from ..config.params import MODEL_KEYS, Params, default_config, resolve_params

#: attributes that measure the machine, not the run (not written to run files)
MACHINE_ATTRS = ("wall_time_s", "steps_per_s")
MACHINE_PREFIX, MACHINE_SUFFIX = "cost_", "_s"


def is_machine_attr(name: str) -> bool:
    return name in MACHINE_ATTRS or (name.startswith(MACHINE_PREFIX) and name.endswith(MACHINE_SUFFIX))


def run_file(ds):
    """The Dataset a run file holds: ``ds`` without the machine's timings (``MACHINE_ATTRS``)."""
    out = ds.copy()
    out.attrs = {k: v for k, v in ds.attrs.items() if not is_machine_attr(k)}
    return out


def _value(v: Any) -> str:
    """A parameter value as --set writes it: whole numbers without a point, other floats in the
    shortest form that reads back to the same float, booleans as true/false."""
    return format_level(v)


def _times(record) -> str:
    return ",".join(format_level(float(t)) for t in record)


def overrides_from_shipped(p: Params, substrate: str) -> dict | None:
    """The --set overrides that turn the shipped parameters of ``substrate`` into ``p`` (every
    model parameter that differs), or None if the package ships no such substrate."""
    shipped = default_config()
    if substrate not in (shipped.get("substrates") or {}):
        return None
    base = resolve_params(shipped, substrate)
    return {k: getattr(p, k) for k in MODEL_KEYS if getattr(p, k) != getattr(base, k)}


def simulate_command(substrate: str, seed: int, hours: float, record: str | Sequence[float],
                     params: Params, stream: int = 0, config_path: str | None = None) -> str:
    """The ``leadercells simulate`` command (without ``--out``) of a run: substrate, seed, hours,
    ``--record full`` or the frame times, the ``--set`` differences from the shipped parameters
    (sorted by key), and ``--stream`` if not 0. A substrate the package does not ship is read from
    ``--config config_path`` (default config/config.yaml, the workflow's) with the differences
    from that config's parameters."""
    sets = overrides_from_shipped(params, substrate)
    parts = ["leadercells", "simulate", "--substrate", substrate, "--seed", str(int(seed)),
             "--hours", format_level(float(hours)),
             "--record", record if isinstance(record, str) else _times(record)]
    if sets is None:
        path = config_path or "config/config.yaml"
        base = resolve_params(path, substrate)
        sets = {k: getattr(params, k) for k in MODEL_KEYS if getattr(params, k) != getattr(base, k)}
        parts += ["--config", path]
    for k in sorted(sets):
        parts += ["--set", f"{k}={_value(sets[k])}"]
    if int(stream):
        parts += ["--stream", str(int(stream))]
    return shlex.join(parts)
