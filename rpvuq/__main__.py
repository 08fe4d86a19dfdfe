"""``python -m rpvuq``: the same command line as the ``rpvuq`` console script."""

import sys

from rpvuq.cli import console

__all__: list[str] = []

if __name__ == "__main__":
    sys.exit(console())
