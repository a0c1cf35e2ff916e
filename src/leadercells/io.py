"""Reading and writing run files (netCDF via xarray), whole or not at all."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import xarray as xr


class RunFileError(OSError):
    """A run file that is missing, truncated or not netCDF; the one-line message names the file."""


def encoding_for(ds: xr.Dataset) -> dict:
    """zlib compression for every variable; float32 fields stay float32."""
    enc = {}
    for name, var in ds.data_vars.items():
        e = {"zlib": True, "complevel": 4}
        if var.dims == ("time", "cell"):
            e["chunksizes"] = (1, max(1, var.shape[1]))
        enc[name] = e
    return enc


def publish(tmp: str, path: str | os.PathLike) -> None:
    """Rename a finished temporary file onto `path` with the permissions of a new file (umask),
    not mkstemp's 0600."""
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    os.replace(tmp, path)


def write_dataset(ds: xr.Dataset, path: str | os.PathLike) -> Path:
    """Write `ds` to `path` atomically: a temporary file in the same folder, then rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding_for(ds))
        publish(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise
    return path


def read_dataset(path: str | os.PathLike) -> xr.Dataset:
    """Open a run file and load it into memory (the file is closed on return).

    Raises RunFileError with a one-line message naming `path` when the file is missing, truncated
    or corrupt (instead of the netCDF library's traceback).
    """
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            return ds.load()
    except (OSError, ValueError, RuntimeError, KeyError) as err:
        first = (str(err).strip().splitlines() or [type(err).__name__])[0]
        raise RunFileError(f"{os.fspath(path)}: not a readable run file (missing, truncated or "
                           f"corrupt; delete it to re-create it): {first}") from None
