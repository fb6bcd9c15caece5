"""``python -m pedthrow``: the calculator's command line (``pedthrow_calc.cli``).

With no arguments it prints a worked reconstruction; ``python -m pedthrow --help`` for more.
"""

import sys

from pedthrow_calc.cli import main

if __name__ == "__main__":
    sys.exit(main())
