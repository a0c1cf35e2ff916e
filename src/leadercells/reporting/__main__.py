"""python -m leadercells.reporting: rewrite (or --check) the generated blocks of documents."""

import sys

from . import main

sys.exit(main())
