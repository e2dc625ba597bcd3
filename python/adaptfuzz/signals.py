"""Signals and loop settings (core classes)."""

from ._core import Actuator, Sensor, Settings, Signal

__all__ = ["Signal", "Settings", "Sensor", "Actuator"]
