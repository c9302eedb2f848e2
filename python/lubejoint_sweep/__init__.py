"""Parameter sweeps of lubejoint co-simulation cases on a Dask cluster.

``python -m lubejoint_sweep sweep SWEEP.toml --out DIR`` runs every case of a sweep file as one
``cosim run --case`` process on a Dask worker and writes a summary table, each case's time
series and a figure per pair of varied parameters (see the README's sweep section).
"""

from .execute import CosimNotFound, Outcome, find_cosim, run_sweep
from .spec import Case, Sweep, SweepError, load

__all__ = ["Case", "CosimNotFound", "Outcome", "Sweep", "SweepError", "find_cosim", "load", "run_sweep"]
