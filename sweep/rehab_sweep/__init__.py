"""Virtual-patient population sweeps of the rehab-fmu controller.

A sweep description (TOML, see `rehab_sweep.spec`) expands into runs; each run is one
`rehab-cosim` process on a Dask worker (`rehab_sweep.runner`), its summary one row of a CSV
table (`rehab_sweep.table`), and `rehab_sweep.report` plots the table; `rehab_sweep.success`
judges the runs of the built-in patients.
"""

from .runner import run_sweep
from .spec import Run, SpecError, Sweep, load, parse

__all__ = ["Run", "SpecError", "Sweep", "load", "parse", "run_sweep"]
__version__ = "0.1.0"
