"""Controllers and the fuzzy systems they adapt (core classes)."""

from ._core import AdaptiveFuzzyController, Controller, GridFls, TriangularPartition
from ._core import FeedbackLinearization, Hybrid, Lqr, Pid, SlidingMode, SwingUp, WangController

__all__ = ["Controller", "AdaptiveFuzzyController", "GridFls", "TriangularPartition", "Pid", "Lqr", "SlidingMode",
           "FeedbackLinearization", "WangController", "Hybrid", "SwingUp"]
from ._core import Modification, RegressorAdaptiveController  # noqa: E402  (issue 4: Theorem 1, robust laws)

__all__ += ["RegressorAdaptiveController", "Modification"]
