"""The optional libraries of adaptfuzz's extras, imported only when a function needs one.

A missing library raises ImportError naming the extra that installs it. The module sits in the
lowest layer of the package, so that design maths and interop alike import through it.
"""

from __future__ import annotations

import importlib
from types import ModuleType

__all__ = ["require"]


def require(module: str, extra: str) -> ModuleType:
    """Import ``module``, or raise ImportError saying which extra of adaptfuzz installs it.

    Parameters
    ----------
    module : str
        The module's dotted name (``"gymnasium"``, ``"control"``).
    extra : str
        The extra of adaptfuzz that installs it (``"gym"``, ``"control"``).

    Returns
    -------
    types.ModuleType
        The imported module.

    Raises
    ------
    ImportError
        When the module cannot be imported: the message gives ``pip install 'adaptfuzz[<extra>]'``
        and the original error.

    Examples
    --------
    >>> from adaptfuzz.extras import require
    >>> require("math", "none").sqrt(4.0)
    2.0
    """
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise ImportError(f"{module} is needed here and is not installed: pip install 'adaptfuzz[{extra}]' ({exc})") from exc
