"""`python -m icub_drake ...`: the same command line as `icub-drake ...`."""

import sys

from icub_drake.cli import main

sys.exit(main())
