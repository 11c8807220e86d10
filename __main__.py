"""``python -m skyshade``: the command line (:mod:`skyshade.cli`)."""
import sys

from .cli import main

sys.exit(main())
