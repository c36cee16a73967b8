"""seatopt: crash-survival sizing of aircraft seats, after NACA Report 1332.

The public API re-exported here; see the modules for the rest.
"""

import os
from importlib.metadata import PackageNotFoundError, version

# IPOPT's MUMPS calls OpenBLAS on small blocks, where a second BLAS thread only spins
# (it adds CPU time without shortening the solve): one thread per process leaves the other
# cores to a sweep's other workers.  Read when the IPOPT plugin first loads.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from .naca1332 import formulas
from .naca1332.formulas import srs
from .physics import pulses, seats, units
from .physics.simulate import Event, Trajectory, simulate

try:
    __version__ = version("seatopt")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0+unknown"

# Loaded on first use: bounds and records import cvxpy, batch numba, both slow to import.
_LAZY_MODULES = {"batch": "physics.batch", "bounds": "bounds", "records": "records"}


# Loaded on first use too: the sizing solver imports CasADi.
_LAZY_NAMES = {"solve": "sizing", "sizing": None}


def __getattr__(name: str):
    import importlib

    if name in _LAZY_MODULES:
        return importlib.import_module(f"{__name__}.{_LAZY_MODULES[name]}")
    if name in _LAZY_NAMES:
        module = importlib.import_module(f"{__name__}.{_LAZY_NAMES[name] or name}")
        return module if _LAZY_NAMES[name] is None else getattr(module, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "batch",
    "bounds",
    "records",
    "formulas",
    "pulses",
    "seats",
    "units",
    "simulate",
    "sizing",
    "solve",
    "srs",
    "Trajectory",
    "Event",
    "__version__",
]
