import sys

from .cli import main

# The guard matters: Dask's worker processes are spawned and import this module again.
if __name__ == "__main__":
    sys.exit(main())
