"""Helpers shared by the workflow scripts: a log file for everything a job prints, and the
package's one atomic writer (`leadercells.core.io.atomic`, `write_csv`: written under a temporary name
in the same folder, renamed into place only once complete, so a killed job never leaves a partial
file behind)."""

import contextlib
import logging
import os
import sys
import traceback

from leadercells.config.params import ConfigError
from leadercells.core.io import RunFileError, atomic, write_csv  # noqa: F401 (atomic, write_csv re-exported for the scripts)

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
