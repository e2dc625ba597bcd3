"""Controllers, the robust modifications of their adaptation laws, the estimators of the error's
derivatives (position-only measurement), and the grid fuzzy systems
the adaptive fuzzy controller adapts (core classes); the adaptive controllers of the literature
(MRAC, L1, the Gaussian RBF network, Wang's indirect, the observer-based output feedback)."""

from ._core import (AdaptiveFuzzyController, AdaptiveGeneralController, Controller, Estimator, FeedbackLinearization, GridFls, Hybrid,
                    L1Controller, Lqr, Modification, Mrac, ObserverFuzzyController, Pid, RbfNetworkController, RegressorAdaptiveController,
                    SlidingMode, SwingUp, TriangularPartition, WangController, WangIndirectController)

__all__ = ["Controller", "AdaptiveFuzzyController", "AdaptiveGeneralController", "RegressorAdaptiveController",
           "Modification", "Estimator", "GridFls", "TriangularPartition", "Pid", "Lqr", "SlidingMode", "FeedbackLinearization",
           "WangController", "Hybrid", "SwingUp", "Mrac", "L1Controller", "RbfNetworkController", "WangIndirectController",
           "ObserverFuzzyController"]
