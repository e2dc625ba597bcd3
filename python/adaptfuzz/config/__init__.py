"""Experiment files (TOML) -> core objects.

- `adaptfuzz.config.experiment`: `Experiment` (load, validate, build, override) and the packaged
  experiments;
- `adaptfuzz.config.registry`: the builders by kind and ``type``, filled by the ``@register``
  decorators of the builder modules imported below: `adaptfuzz.config.plants`,
  `adaptfuzz.config.frictions`, `adaptfuzz.config.signals`, `adaptfuzz.config.modifications`,
  `adaptfuzz.config.controllers`, `adaptfuzz.config.literature_plants` and
  `adaptfuzz.config.literature_controllers` (the adaptive-control literature's), `adaptfuzz.config.fis`; the bridges to other tools (Python-callable,
  python-control, Gymnasium and FMU plants) are builders of `adaptfuzz.interop`, found through the
  registry's `BRIDGES`;
- `adaptfuzz.config.schema` and `adaptfuzz.config.documents`: the declaration of every table and what is
  derived from it (the checks, the JSON Schema, the reference pages);
- `adaptfuzz.config.build`: `build_controller`, a ready controller from keyword arguments named as
  the keys;
- `adaptfuzz.config.values`: numbers ("pi/6"), lists, gains, seeds and Theta-hat(0), read once for all;
- `adaptfuzz.config.overrides`: dotted keys with list items (``controller.design.q[0]``);
- `adaptfuzz.config.tables`: a table's keys and the core call it maps onto, errors naming the key.
"""

from ..errors import ConfigError
from . import build, controllers, fis, frictions, literature_controllers, literature_plants, modifications, plants, signals
from .build import build_controller, build_controller_design
from .controllers import ControllerBuild
from .experiment import TOP_LEVEL, Built, Experiment, packaged_experiments, packaged_text
from .plants import PlantBuild
from .registry import CONTROLLERS, FRICTIONS, MODIFICATIONS, PLANTS, REGISTRY, SIGNALS, Registry, register
from .values import number_expression

__all__ = ["ConfigError", "build_controller", "build_controller_design", "Experiment", "Built", "PlantBuild", "ControllerBuild", "TOP_LEVEL", "packaged_experiments",
           "packaged_text", "Registry", "REGISTRY", "register", "PLANTS", "FRICTIONS", "SIGNALS", "CONTROLLERS",
           "MODIFICATIONS", "number_expression", "controllers", "fis", "frictions", "modifications", "plants", "signals", "build",
           "literature_plants", "literature_controllers"]
