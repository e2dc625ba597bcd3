"""The builder registries of experiment files: a table's ``type`` -> the function that builds it.

Builder modules register themselves with a decorator::

    @register("plant", "pendulum")
    def pendulum(table, path, ctx) -> PlantBuild: ...

and the loader looks the builder up by kind and type (``REGISTRY.build("plant", table, "plant", ctx)``).
An unknown or missing type is a ConfigError that names the key and the known types.
"""

from __future__ import annotations

import difflib
import importlib
from typing import Any, Callable

from .schema import check, use_registry
from .tables import Context

__all__ = ["Registry", "REGISTRY", "register", "PLANTS", "FRICTIONS", "SIGNALS", "CONTROLLERS", "MODIFICATIONS"]

KINDS = ("plant", "friction", "signal", "controller", "modification", "estimator")

#: The types whose builders are bridges to other tools (`adaptfuzz.interop`): (kind, type) -> the
#: module that registers it, imported the first time the type is named or the kind is listed.
BRIDGES = {("plant", "python"): "adaptfuzz.interop.plants", ("plant", "python-control"): "adaptfuzz.interop.plants",
           ("plant", "gymnasium"): "adaptfuzz.interop.plants", ("plant", "fmu"): "adaptfuzz.interop.fmu"}


class Registry:
    """Builders by kind ("plant", "controller", ...) and type name ("pendulum", "pid", ...).

    A builder is called as ``builder(table, path, ctx, *args)``: the table, its dotted path in the
    file (for messages), the `Context` and what the kind passes besides (a controller's builder
    gets the plant's `PlantBuild`).

    Parameters
    ----------
    kinds : sequence of str, optional
        The kinds it holds; by default plant, friction, signal, controller, modification and estimator.
    default_types : dict of str to str, optional
        Kind -> the type of a table without ``type`` ({"friction": "stribeck"}).
    bridges : dict, optional
        (kind, type) -> the module whose import registers that type (`BRIDGES`).

    Examples
    --------
    >>> from adaptfuzz.config import REGISTRY
    >>> "pendulum" in REGISTRY["plant"], "pid" in REGISTRY["controller"]
    (True, True)
    """

    def __init__(self, kinds=KINDS, default_types=None, bridges=None):
        self._builders: dict[str, dict[str, Callable]] = {k: {} for k in kinds}
        self._bridges: dict[tuple[str, str], str] = dict(bridges or {})
        self._schemas: dict[str, dict[str, type]] = {k: {} for k in kinds}
        self._defaults: dict[str, str] = dict(default_types or {})

    def __getitem__(self, kind: str) -> dict[str, Callable]:
        """The builders of one kind (type name -> builder).

        Parameters
        ----------
        kind : str
            "plant", "friction", "signal", "controller" or "modification".

        Returns
        -------
        dict of str to callable
            The registered builders by type name (the registry's own dict), the bridges' among them.
        """
        self._load(kind)
        return self._builders[kind]

    def _load(self, kind: str, name: str | None = None) -> None:
        """Import the bridges of ``kind`` not yet registered (only that of ``name`` when given)."""
        for (k, n), module in list(self._bridges.items()):
            if k == kind and (name is None or n == name) and n not in self._builders[kind]:
                importlib.import_module(module)

    def register(self, kind: str, name: str, schema: type | None = None) -> Callable[[Callable], Callable]:
        """Decorator: register the decorated function as the builder of ``[kind] type = name``.

        Parameters
        ----------
        kind : str
            The kind of table it builds.
        name : str
            The ``type`` value that selects it.
        schema : type, optional
            The table's declaration (a `adaptfuzz.config.schema.Table` subclass): `build` checks
            the table against it before the builder runs; the JSON Schema, the reference and the
            app's controls are derived from it.

        Returns
        -------
        callable
            The decorator; it returns the function unchanged.

        Raises
        ------
        ValueError
            When the decorator is applied and ``name`` is already registered for ``kind``.
        """
        builders = self._builders[kind]

        def add(fn: Callable) -> Callable:
            if name in builders:
                raise ValueError(f"{kind} type {name!r} is registered twice ({builders[name].__module__} and {fn.__module__})")
            builders[name] = fn
            if schema is not None:
                self._schemas[kind][name] = schema
            return fn
        return add

    def schema(self, kind: str, name: str) -> type | None:
        """The declaration of ``[kind] type = name`` (None when the builder has none).

        Parameters
        ----------
        kind : str
            The kind of table.
        name : str
            The type name.

        Returns
        -------
        type or None
            The `adaptfuzz.config.schema.Table` subclass registered with the builder.
        """
        self._load(kind, name)
        return self._schemas[kind].get(name)

    def default_type(self, kind: str) -> str | None:
        """The type of a ``kind`` table that has no ``type`` key ("stribeck" for a friction), or None.

        Parameters
        ----------
        kind : str
            The kind of table.

        Returns
        -------
        str or None
            The default type, None when ``type`` is required.
        """
        return self._defaults.get(kind)

    def type_of(self, kind: str, table: dict, path: str, ctx: Context, default: str | None = None) -> str:
        """The table's ``type`` (or ``default``), checked against the registered types.

        Parameters
        ----------
        kind : str
            The kind of table.
        table : dict
            The table.
        path : str
            Its dotted path in the file, for messages.
        ctx : Context
            The file being read.
        default : str, optional
            The type when the table has none.

        Returns
        -------
        str
            The type name.

        Raises
        ------
        ConfigError
            When the type is missing or unknown (the message lists the known types and suggests
            the closest one).
        """
        t = table.get("type", default)
        if isinstance(t, str) and (kind, t) in self._bridges:
            self._load(kind, t)
        builders = self._builders[kind] if isinstance(t, str) and t in self._builders[kind] else self[kind]
        if t is None:
            raise ctx.error(f"{path}.type", f"missing; expected one of {', '.join(sorted(builders))}")
        if not isinstance(t, str) or t not in builders:
            hint = difflib.get_close_matches(str(t), list(builders), n=1)
            extra = f"; did you mean {hint[0]!r}?" if hint else ""
            raise ctx.error(f"{path}.type", f"unknown type {t!r}; expected one of {', '.join(sorted(builders))}{extra}")
        return t

    def build(self, kind: str, table: dict, path: str, ctx: Context, *args, default: str | None = None) -> Any:
        """Build ``table`` (found at ``path``) with the builder its ``type`` names.

        Parameters
        ----------
        kind : str
            The kind of table.
        table : dict
            The table.
        path : str
            Its dotted path in the file, for messages.
        ctx : Context
            The file being read.
        *args
            Passed on to the builder (the `PlantBuild` for a controller).
        default : str, optional
            The type when the table has none.

        Returns
        -------
        object
            What the builder returns: a `PlantBuild`, a `ControllerBuild`, a core object.

        Raises
        ------
        ConfigError
            When the type is missing or unknown, or the builder refuses the table.
        """
        t = self.type_of(kind, table, path, ctx, default if default is not None else self.default_type(kind))
        declared = self._schemas[kind].get(t)
        if declared is not None:
            check(table, declared, path, ctx, typed=True, values=False)
        built = self._builders[kind][t](table, path, ctx, *args)
        if declared is not None:
            check(table, declared, path, ctx, typed=True)
        return built


REGISTRY = Registry(default_types={"friction": "stribeck"}, bridges=BRIDGES)
use_registry(REGISTRY)
register = REGISTRY.register
# the registry's own dicts (a bridge's type joins PLANTS when its module is imported)
PLANTS = REGISTRY._builders["plant"]
FRICTIONS = REGISTRY._builders["friction"]
SIGNALS = REGISTRY._builders["signal"]
CONTROLLERS = REGISTRY._builders["controller"]
MODIFICATIONS = REGISTRY._builders["modification"]
