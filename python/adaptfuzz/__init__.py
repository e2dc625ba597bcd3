"""adaptfuzz: Lyapunov-based adaptive fuzzy control (Chaoui & Gualous) with a Rust core.

>>> import adaptfuzz
>>> result = adaptfuzz.simulate(adaptfuzz.Experiment.load("paper"))
>>> result.status, round(result.metrics["rms_e1_steady"], 5)
('ok', 0.00082)

The public names are imported on first use (PEP 562), so that ``import adaptfuzz`` and a command
that needs only part of the package do not pay for the rest (the tuning search, the file
readers, the analysis modules).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from . import _core
from ._core import FuzzySystem
from .errors import AdaptfuzzError, ConfigError, DesignError, ExportError, FormatError, ParameterError

if TYPE_CHECKING:
    from . import analysis, controllers, design, fuzzy, io, metrics, plants, signals
    from .config import Experiment, build_controller
    from .simulation import Result, simulate, simulate_many
    from .reports import tune

__all__ = ["Experiment", "build_controller", "simulate", "simulate_many", "Result", "AdaptfuzzError", "ConfigError", "ParameterError",
           "DesignError", "FormatError", "ExportError", "FuzzySystem", "plants", "controllers", "signals", "fuzzy", "io",
           "design", "metrics", "analysis", "tune"]

#: The public modules, imported on first access.
_MODULES = frozenset({"plants", "controllers", "signals", "fuzzy", "io", "design", "metrics", "analysis"})

#: The public names defined in a module of the package, imported from it on first access.
_NAMES = {"Experiment": "config", "build_controller": "config", "Result": "simulation", "simulate": "simulation",
          "simulate_many": "simulation", "tune": "reports", "__version__": "version"}


def _plant_to_nlsys(self):
    """This plant as a python-control ``NonlinearIOSystem`` (continuous time; inputs u and d, outputs
    the state): `adaptfuzz.interop.control.plant_system` of it (needs the ``control`` extra)."""
    return importlib.import_module(f"{__name__}.interop.control").plant_system(self)


def _controller_to_nlsys(self, ts: float):
    """This controller as a python-control discrete-time system of period ``ts`` whose states are
    Theta-hat: `adaptfuzz.interop.control.controller_system` of it (needs the ``control`` extra)."""
    return importlib.import_module(f"{__name__}.interop.control").controller_system(self, ts)


# The bridge to python-control is Python (adaptfuzz.interop.control); the core's classes get it
# as a method here, so that the extension imports no module of the package. Like the public names
# below, the bridge is imported on first use (the package's root sits above every layer).
for _cls, _method in ((_core.Plant, _plant_to_nlsys), (_core.AdaptiveFuzzyController, _controller_to_nlsys),
                      (_core.RegressorAdaptiveController, _controller_to_nlsys),
                      (_core.AdaptiveGeneralController, _controller_to_nlsys)):
    _method.__name__ = _method.__qualname__ = "to_nlsys"
    setattr(_cls, "to_nlsys", _method)
del _cls, _method


def __getattr__(name: str):
    if name in _MODULES:
        return importlib.import_module(f"{__name__}.{name}")
    if name in _NAMES:
        value = getattr(importlib.import_module(f"{__name__}.{_NAMES[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
