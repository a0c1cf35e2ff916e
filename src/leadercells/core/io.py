"""Reading and writing outputs: run files (netCDF via xarray) and the one atomic writer that
every output of the package and the workflow goes through (whole or not at all)."""

from __future__ import annotations

import contextlib
import os
import secrets
import signal
import threading
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING

import xarray as xr

from ..errors import RunFileError

if TYPE_CHECKING:
    import pandas as pd


def encoding_for(ds: xr.Dataset) -> dict:
    """zlib compression for every variable; float32 fields stay float32."""
    enc = {}
    for name, var in ds.data_vars.items():
        e = {"zlib": True, "complevel": 4}
        if var.dims == ("time", "cell"):
            e["chunksizes"] = (1, max(1, var.shape[1]))
        enc[name] = e
    return enc


def temp_path(path: str | os.PathLike) -> str:
    """A fresh hidden sibling of `path` that keeps its suffix (plotting libraries read the
    format from it): '<folder>/.<stem>.<random>.tmp<suffix>'. Not created, so the writer
    creates it with the permissions of any new file (umask), not mkstemp's 0600."""
    head, tail = os.path.split(os.fspath(path))
    stem, suffix = os.path.splitext(tail)
    return os.path.join(head, f".{stem}.{secrets.token_hex(4)}.tmp{suffix}")


class Terminated(SystemExit):
    """SIGTERM arrived during an atomic write (a batch scheduler's scancel or time limit)."""


def _raise_terminated(signum, frame):
    raise Terminated(128 + signum)


@contextlib.contextmanager
def _sigterm_raises() -> Iterator[None]:
    """While the block runs, SIGTERM raises `Terminated` (exit status 143) instead of ending the
    process on the spot, so that `atomic` removes its temporary files: SLURM sends SIGTERM at
    scancel and at a job's time limit, SIGKILL only KillWait seconds later. Only where Python's
    default action stands (main thread, no handler of the caller's own)."""
    if threading.current_thread() is not threading.main_thread() or \
            signal.getsignal(signal.SIGTERM) is not signal.SIG_DFL:
        yield
        return
    signal.signal(signal.SIGTERM, _raise_terminated)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, signal.SIG_DFL)


@contextlib.contextmanager
def atomic(*paths: str | os.PathLike) -> Iterator:
    """The one writer of outputs, whole or not at all: yield temporary names for `paths` (one
    name, or a list for several), then rename each onto its path if the block succeeds; on an
    error, or if the block left a path unwritten (FileNotFoundError naming it), remove the
    temporary files and write nothing; a SIGTERM during the block is such an error
    (`_sigterm_raises`). Folders are created.

        with atomic("a.png", "a.pdf") as (png, pdf):
            fig.savefig(png); fig.savefig(pdf)
    """
    if not paths:
        raise TypeError("atomic: expected at least one output path")
    temps = [temp_path(p) for p in paths]
    for p in paths:
        os.makedirs(os.path.dirname(os.path.abspath(p)), exist_ok=True)
    with _sigterm_raises():
        try:
            yield temps[0] if len(temps) == 1 else temps
            for tmp, final in zip(temps, paths):
                if not os.path.exists(tmp):
                    raise FileNotFoundError(f"{os.fspath(final)}: the writer finished without "
                                            f"writing it")
            for tmp, final in zip(temps, paths):
                os.replace(tmp, final)
        finally:
            for tmp in temps:
                with contextlib.suppress(FileNotFoundError):
                    os.remove(tmp)


def atomic_write(path: str | os.PathLike, write: Callable[[str], object]) -> Path:
    """Call write(tmp) on a temporary name of `path`, then rename it onto `path` (`atomic`)."""
    with atomic(path) as tmp:
        write(tmp)
    return Path(path)


def write_csv(df: pd.DataFrame, path: str | os.PathLike) -> Path:
    """`df.to_csv(path, index=False)`, atomically."""
    return atomic_write(path, lambda tmp: df.to_csv(tmp, index=False))


def write_dataset(ds: xr.Dataset, path: str | os.PathLike) -> Path:
    """Write `ds` to `path` atomically (`atomic`), zlib-compressed (`encoding_for`)."""
    return atomic_write(path, lambda tmp: ds.to_netcdf(tmp, engine="netcdf4",
                                                      encoding=encoding_for(ds)))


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
