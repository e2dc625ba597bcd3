"""Controllers, the robust modifications of their adaptation laws, the estimators of the error's
derivatives (position-only measurement), and the grid fuzzy systems
the adaptive fuzzy controller adapts (core classes)."""

from ._core import (AdaptiveFuzzyController, AdaptiveGeneralController, Controller, Estimator, FeedbackLinearization, GridFls, Hybrid,
                    Lqr, Modification, Pid, RegressorAdaptiveController, SlidingMode, SwingUp, TriangularPartition,
                    WangController)

__all__ = ["Controller", "AdaptiveFuzzyController", "AdaptiveGeneralController", "RegressorAdaptiveController",
           "Modification", "Estimator", "GridFls", "TriangularPartition", "Pid", "Lqr", "SlidingMode", "FeedbackLinearization",
           "WangController", "Hybrid", "SwingUp"]
