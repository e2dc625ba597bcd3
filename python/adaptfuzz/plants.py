"""Plant models (core classes)."""

from ._core import Pendulum, Plant, StribeckFriction
from ._core import CartPole, DcMotor, LuGreFriction, PythonPlant, TanhFriction

__all__ = ["Plant", "Pendulum", "StribeckFriction", "CartPole", "DcMotor", "PythonPlant", "TanhFriction", "LuGreFriction"]
