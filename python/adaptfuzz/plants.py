"""Plant models and friction models (core classes)."""

from ._core import (CartPole, CompanionPlant, DcMotor, Duffing, FlexibleJoint, LuGreFriction, Maglev, Pendulum, Plant, PythonPlant, Rohrs,
                    StribeckFriction, TanhFriction, VanDerPol)

__all__ = ["Plant", "Pendulum", "CartPole", "DcMotor", "CompanionPlant", "Rohrs", "Duffing", "VanDerPol", "Maglev", "FlexibleJoint",
           "PythonPlant", "StribeckFriction", "TanhFriction", "LuGreFriction"]
