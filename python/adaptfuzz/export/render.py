"""The exports' C templates: package data files under ``templates/`` (Jinja2), rendered here.

A template is C with Jinja2 tags; this module loads it from the installed package and fills it
in. Values the templates print are already C text (literals, tables) or plain numbers and names;
a name a template uses and is not given is an error (``StrictUndefined``), never an empty string.
"""

from __future__ import annotations

import functools
from importlib import resources

__all__ = ["render", "template_names"]


@functools.cache
def _environment():
    import jinja2  # noqa: PLC0415  (only the exports need it)

    return jinja2.Environment(loader=jinja2.PackageLoader("adaptfuzz.export", "templates"), undefined=jinja2.StrictUndefined,
                              trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True, autoescape=False)


def render(name: str, **values) -> str:
    """The template ``templates/<name>`` filled in with ``values``.

    Parameters
    ----------
    name : str
        The template's path below ``templates/`` ("controller.c", "fmi/common.c", ...).
    **values
        The names the template uses.

    Returns
    -------
    str
        The C text.
    """
    return _environment().get_template(name).render(**values)


def template_names(folder: str) -> tuple[str, ...]:
    """The stems of the templates in ``templates/<folder>``, sorted (the t-norms the C export prints).

    Parameters
    ----------
    folder : str
        A folder below ``templates/``.

    Returns
    -------
    tuple of str
        The file names without their suffix.
    """
    root = resources.files("adaptfuzz.export").joinpath("templates", folder)
    return tuple(sorted(p.name.rsplit(".", 1)[0] for p in root.iterdir() if p.name.endswith(".c")))
