"""Plant models (core classes)."""

from ._core import Pendulum, Plant, StribeckFriction

__all__ = ["Plant", "Pendulum", "StribeckFriction"]
