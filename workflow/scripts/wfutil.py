"""Helpers shared by the workflow scripts: a log file for everything a job prints, and atomic
outputs (written under a temporary name in the same folder, renamed into place only once complete,
so a killed job never leaves a partial file behind)."""

import contextlib
import logging
import os
import sys
import traceback

from leadercells.io import RunFileError
from leadercells.params import ConfigError

#: Failures whose message says everything (which file or key, what is wrong): the job reports
#: them as one line, in its log and on the terminal, without a traceback.
ONE_LINE_ERRORS = (RunFileError, ConfigError)


@contextlib.contextmanager
def logged(log_path):
    """Send prints, warnings, logging and an eventual traceback of the block to `log_path`.

    A `ONE_LINE_ERRORS` failure is written as one line to the log and to the job's stderr, and the
    job exits with status 1."""
    os.makedirs(os.path.dirname(log_path) or ".", exist_ok=True)
    with open(log_path, "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
        logging.basicConfig(stream=log, level=logging.WARNING, force=True,
                            format="%(asctime)s %(levelname)s %(name)s: %(message)s")
        logging.getLogger("leadercells").setLevel(logging.INFO)
        try:
            yield
        except ONE_LINE_ERRORS as err:
            for stream in (log, sys.__stderr__):
                print(f"error: {err}", file=stream, flush=True)
            raise SystemExit(1) from None
        except BaseException:
            traceback.print_exc(file=log)
            raise


def temp_name(path):
    """A hidden sibling of `path` with the same suffix (plotting libraries read the format from it)."""
    head, tail = os.path.split(os.fspath(path))
    stem, suffix = os.path.splitext(tail)
    return os.path.join(head, f".{stem}.tmp-{os.getpid()}{suffix}")


@contextlib.contextmanager
def atomic(*paths):
    """Yield temporary names for `paths`; rename them all into place if the block succeeds."""
    temps = [temp_name(p) for p in paths]
    for p in paths:
        os.makedirs(os.path.dirname(os.fspath(p)) or ".", exist_ok=True)
    try:
        yield temps[0] if len(temps) == 1 else temps
        for tmp, final in zip(temps, paths):
            if not os.path.exists(tmp):
                raise FileNotFoundError(f"{final}: the job finished without writing it")
            os.replace(tmp, final)
    finally:
        for tmp in temps:
            with contextlib.suppress(FileNotFoundError):
                os.remove(tmp)


def write_csv(df, path):
    """`df.to_csv(path, index=False)`, atomically."""
    with atomic(path) as tmp:
        df.to_csv(tmp, index=False)
