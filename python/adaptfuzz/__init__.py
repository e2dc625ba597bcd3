"""adaptfuzz: Lyapunov-based adaptive fuzzy control (Chaoui & Gualous) with a Rust core.

>>> import adaptfuzz
>>> result = adaptfuzz.simulate(adaptfuzz.Experiment.load("paper"))
>>> result.status, round(result.metrics["rms_e1_steady"], 5)
('ok', 0.00082)
"""

from . import _core, analysis, controllers, design, fuzzy, io, metrics, plants, signals
from ._core import FuzzySystem
from .config import Experiment, build_controller
from .errors import AdaptfuzzError, ConfigError, DesignError, ExportError, FormatError, ParameterError
from .simulation import Result, simulate, simulate_many
from .studies.tune import tune

from .version import __version__
__all__ = ["Experiment", "build_controller", "simulate", "simulate_many", "Result", "AdaptfuzzError", "ConfigError", "ParameterError",
           "DesignError", "FormatError", "ExportError", "FuzzySystem", "plants", "controllers", "signals", "fuzzy", "io",
           "design", "metrics", "analysis", "tune"]
