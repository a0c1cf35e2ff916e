"""Helpers shared by the workflow scripts: a log file for everything a job prints, and the
package's one atomic writer (`leadercells.io.atomic`, `write_csv`: written under a temporary name
in the same folder, renamed into place only once complete, so a killed job never leaves a partial
file behind)."""

import contextlib
import logging
import os
import traceback

from leadercells.io import atomic, write_csv  # noqa: F401 (re-exported for the scripts)


@contextlib.contextmanager
def logged(log_path):
    """Send prints, warnings, logging and an eventual traceback of the block to `log_path`."""
    os.makedirs(os.path.dirname(log_path) or ".", exist_ok=True)
    with open(log_path, "w") as log, contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
        logging.basicConfig(stream=log, level=logging.WARNING, force=True,
                            format="%(asctime)s %(levelname)s %(name)s: %(message)s")
        logging.getLogger("leadercells").setLevel(logging.INFO)
        try:
            yield
        except BaseException:
            traceback.print_exc(file=log)
            raise
