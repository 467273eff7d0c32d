"""python3 -m lwr_report (with analysis/report on the path): the same as lwr-report."""
import sys

from .cli import main

sys.exit(main())
