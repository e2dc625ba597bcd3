"""What the app's panels share: sizes and colours, and small helpers for Bokeh models (a source
replaced only when its data change, a corner label, CSS classes, number texts)."""

from __future__ import annotations

import math

import numpy as np
from bokeh.models import ColumnDataSource, Label
from bokeh.palettes import Category10_10

from .session import BASELINES

__all__ = ["set_data", "label", "css", "fmt", "input_name", "WIDTH", "HEIGHT", "CURRENT", "PREVIOUS", "BASELINE_COLORS",
           "SET_LABELS_5"]

SET_LABELS_5 = ("NL", "NS", "Z", "PS", "PL")
WIDTH, HEIGHT = 374, 250   # three plots and the 390 px control tabs within 1,600 px
CURRENT, PREVIOUS = "#1f5fbf", "#9a9a9a"
BASELINE_COLORS = dict(zip(BASELINES, [Category10_10[i] for i in (1, 2, 3, 4, 6)]))


def set_data(src: ColumnDataSource, data: dict) -> None:
    """Replace a source's data unless it holds the same already.

    Every assignment of ``data`` is sent to the browser and redrawn there, so an unchanged curve
    is left alone: same columns, and in each the same shape, kind and values (NaNs equal).

    Parameters
    ----------
    src : bokeh.models.ColumnDataSource
        The source.
    data : dict
        Its new columns, name to array or list.
    """
    old = src.data
    if old.keys() == data.keys() and all(_same(old[k], data[k]) for k in data):
        return
    src.data = data


def _same(a, b) -> bool:
    try:
        a, b = np.asarray(a), np.asarray(b)
    except ValueError:
        return False
    return a.shape == b.shape and a.dtype.kind == b.dtype.kind and bool(np.array_equal(a, b, equal_nan=a.dtype.kind == "f"))


def input_name(name: str, i: int) -> str:
    """The name of a fuzzy system's input i, which the controller feeds with e(i+1).

    Parameters
    ----------
    name : str
        The input's name in the system.
    i : int
        Its position.

    Returns
    -------
    str
        ``name``, or ``"name = e<i+1>"`` when it is not already that.
    """
    return name if name == f"e{i + 1}" else f"{name} = e{i + 1}"


def label(**kw) -> Label:
    """A text in a plot's lower-left corner, on a translucent white box.

    Changing its text repaints the plot only (a title's change would lay the page out again).

    Parameters
    ----------
    **kw
        Properties of `bokeh.models.Label` that replace the defaults (``x``, ``y`` in screen
        pixels, ``text``, ``text_font_size``...).

    Returns
    -------
    bokeh.models.Label
        The label, to add to a plot.
    """
    opts = dict(x=4, y=4, x_units="screen", y_units="screen", text="", text_font_size="9pt", background_fill_color="white",
                background_fill_alpha=0.75)
    opts.update(kw)
    return Label(**opts)


def css(name: str) -> list[str]:
    """The CSS classes a widget carries in the page, for tests and styling.

    Parameters
    ----------
    name : str
        A name, usually a dotted key.

    Returns
    -------
    list of str
        One class, ``af-`` and the name with every character that is not a letter or a digit
        replaced by ``-``.

    Examples
    --------
    >>> from adaptfuzz.app.widgets import css
    >>> css("controller.design.poles")
    ['af-controller-design-poles']
    """
    return ["af-" + "".join(c if c.isalnum() else "-" for c in name)]


def fmt(v) -> str:
    """A metric as the page shows it: 4 significant digits, "–" for none or NaN, "∞" for infinity.

    Parameters
    ----------
    v : float or None
        The value.

    Returns
    -------
    str
        Its text.
    """
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    if isinstance(v, float) and math.isinf(v):
        return "∞"
    return f"{v:.4g}"
