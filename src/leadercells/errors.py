"""Every exception of the package, in one module that imports nothing of it.

Each carries a one-line message that names what went wrong and what to change; the command
line and the workflow print that line without a traceback.
"""

from __future__ import annotations


class ConfigError(ValueError):
    """A bad configuration value or key; the message names the key, expected and given."""


class RunFileError(OSError):
    """A run file that is missing, truncated or not netCDF; the one-line message names the file."""


class ReferenceValueError(ValueError):
    """A bad value or key in the reference file (config/reference.yaml); the message names the key."""


class NumericalInstability(RuntimeError):
    """A run went unstable: the message names the step, time, dt, displacement and a dt to try.

    Attributes: step, t (h), dt (h), max_displacement (um), suggested_dt (h), and speed_trace, a
    (steps, 2) array of (time h, largest |v| um/h) for every step up to the failure.
    """

    def __init__(self, message, **info):
        super().__init__(message)
        self.__dict__.update(info)


__all__ = ["ConfigError", "NumericalInstability", "ReferenceValueError", "RunFileError"]
