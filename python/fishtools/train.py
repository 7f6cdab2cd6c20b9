"""``python -m fishtools.train``: learns a policy for a fish environment
with CMA-ES; see :mod:`fishtools.gym.train`."""

import sys

from .gym.train import main

if __name__ == "__main__":
    sys.exit(main())
