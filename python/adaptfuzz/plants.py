"""Plant models (core classes)."""

from ._core import Pendulum, Plant, StribeckFriction
from ._core import CartPole, DcMotor, LuGreFriction, PythonPlant, TanhFriction

__all__ = ["Plant", "Pendulum", "StribeckFriction", "CartPole", "DcMotor", "PythonPlant", "TanhFriction", "LuGreFriction"]
from ._core import CompanionPlant  # noqa: E402  (issue 4: eq. 1, any order)

__all__ += ["CompanionPlant"]
