"""Figures on matplotlib's Agg canvas (files, no display, no pyplot and no global backend switch),
the one way they are saved, long lines thinned to what the saved pixels can show, and labels in
plain Unicode text (subscripts, superscripts, a hat) with log axes labelled the same way, so that
no figure needs mathtext's parser."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.layout_engine import PlaceHolderLayoutEngine
from matplotlib.ticker import FuncFormatter, LogLocator, MaxNLocator, NullLocator

__all__ = ["DPI", "PNG_COMPRESS_LEVEL", "figure", "subplots", "save", "thin", "plot", "sub", "sup", "HAT", "log_axis",
           "margins", "tight_layout", "label", "DIMENSIONLESS", "NO_UNIT"]

#: What an axis label says of a quantity without a unit (a membership degree, a fraction, a count).
DIMENSIONLESS = "(dimensionless)"

#: What an axis label says where the unit is not known: a plant that states none (its state units
#: are ""), a fuzzy system read from a file (files carry no units), fitted data.
NO_UNIT = "(unit not given)"

_SUB = str.maketrans("0123456789+-=()", "₀₁₂₃₄₅₆₇₈₉₊₋₌₍₎")
_SUP = str.maketrans("0123456789+-=()", "⁰¹²³⁴⁵⁶⁷⁸⁹⁺⁻⁼⁽⁾")

#: The combining circumflex: ``"θ" + HAT`` reads as theta-hat (drawn over lower-case letters;
#: over a capital it collides with the letter).
HAT = "\u0302"

#: Resolution of the saved figures (dots per inch). Figures are created at it, so that the layout
#: is measured with the text sizes the file is drawn with (and matplotlib's text caches serve both).
DPI = 110

#: zlib level of the saved PNG files: 3 encodes the figures in two thirds of the time of PIL's
#: default 6, for files about 7 % larger (measured on the paper run's five figures: 0.075 s
#: against 0.11 s, 444 kB against 416 kB).
PNG_COMPRESS_LEVEL = 3

#: Thinning buckets per pixel of the figure's width: two, so that a bucket is at most half a pixel
#: column of any axes in the figure.
BUCKETS_PER_PIXEL = 2


def label(name: str, unit: str | None) -> str:
    """An axis label: ``name [unit]``, or ``name (unit not given)`` when the unit is empty or None.

    Parameters
    ----------
    name : str
        The quantity ("angle", "|e₁|").
    unit : str or None
        Its unit ("rad"); "1" for a dimensionless quantity.

    Returns
    -------
    str
        The label.

    Examples
    --------
    >>> label("angle", "rad"), label("x1", ""), label("degree", "1")
    ('angle [rad]', 'x1 (unit not given)', 'degree (dimensionless)')
    """
    if unit == "1":
        return f"{name} {DIMENSIONLESS}"
    return f"{name} [{unit}]" if unit else f"{name} {NO_UNIT}"


def figure(figsize=None, dpi: int = DPI) -> Figure:
    """A figure on its own Agg canvas.

    Parameters
    ----------
    figsize : (float, float), optional
        Width and height, inches (default: matplotlib's).
    dpi : int, default DPI
        Resolution the figure is laid out at (give the one it is saved at).

    Returns
    -------
    matplotlib.figure.Figure
        The figure (no pyplot state: it is freed when no longer referenced).
    """
    fig = Figure(figsize=figsize, dpi=dpi)
    FigureCanvasAgg(fig)
    return fig


def subplots(nrows: int = 1, ncols: int = 1, *, figsize=None, dpi: int = DPI, **kwargs):
    """A figure on its own Agg canvas and a grid of axes, as ``pyplot.subplots``.

    Parameters
    ----------
    nrows, ncols : int, default 1
        The grid.
    figsize : (float, float), optional
        Width and height, inches (default: matplotlib's).
    dpi : int, default DPI
        Resolution the figure is laid out at.
    **kwargs
        Passed to `matplotlib.figure.Figure.subplots` (sharex, squeeze, gridspec_kw, ...).

    Returns
    -------
    fig : matplotlib.figure.Figure
        The figure.
    ax : matplotlib.axes.Axes or numpy.ndarray of them
        The axes.
    """
    fig = figure(figsize, dpi)
    return fig, fig.subplots(nrows, ncols, **kwargs)


def save(fig, path, dpi: int = DPI) -> Path:
    """Write a figure to a file (a PNG at zlib level `PNG_COMPRESS_LEVEL`).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str or Path
        The file (its suffix gives the format).
    dpi : int, default DPI
        Resolution.

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    if isinstance(fig.get_layout_engine(), PlaceHolderLayoutEngine):
        # left by tight_layout, which has placed the axes: savefig would draw the whole figure
        # once without output before drawing it into the file (a layout engine's pass)
        fig.set_layout_engine(None)
    if path.suffix.lower() == ".png":
        fig.savefig(path, dpi=dpi, pil_kwargs={"compress_level": PNG_COMPRESS_LEVEL})
    else:
        fig.savefig(path, dpi=dpi)
    return path


def thin(x, y, buckets: int) -> np.ndarray:
    """The indices of the points of a line that its drawing at ``buckets`` columns can show.

    The x range is cut into ``buckets`` equal columns; of each column the first and the last
    point, the smallest and the largest y are kept (the M4 rule: a line drawn through them covers
    the same pixels as the line through every point, when a column is at most a pixel wide), and
    so are the points that are not finite and their neighbours (the gaps of a line stay where
    they were, with the same ends). Peaks, steps and the envelope of a fast oscillation are kept
    exactly.

    Parameters
    ----------
    x : array_like
        (n,) abscissae, non-decreasing (a line that is not is returned whole).
    y : array_like
        (n,) ordinates.
    buckets : int
        Columns, >= 1.

    Returns
    -------
    numpy.ndarray
        Increasing indices into ``x`` and ``y``; every index when thinning would keep most points.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0.0, 1.0, 10_001)
    >>> keep = thin(t, np.sin(40 * t), 100)
    >>> keep.size < 401, np.max(np.sin(40 * t[keep])) == np.max(np.sin(40 * t))
    (True, True)
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    n = x.size
    if n <= 4 * buckets or n != y.size or not np.all(np.isfinite(x)) or x[-1] <= x[0] or np.any(np.diff(x) < 0):
        return np.arange(n)
    col = np.minimum(((x - x[0]) * (buckets / (x[-1] - x[0]))).astype(np.int64), buckets - 1)
    starts = np.flatnonzero(np.r_[True, col[1:] != col[:-1]])
    sizes = np.diff(np.r_[starts, n])
    which = np.repeat(np.arange(starts.size), sizes)   # the bucket of each point
    bad = ~np.isfinite(y)
    lo = np.where(bad, np.inf, y)
    hi = np.where(bad, -np.inf, y)
    keep = np.zeros(n, dtype=bool)
    keep[starts] = True
    keep[starts + sizes - 1] = True
    for values, reduce in ((lo, np.minimum), (hi, np.maximum)):
        at = np.flatnonzero(values == reduce.reduceat(values, starts)[which])
        first = np.r_[True, which[at[1:]] != which[at[:-1]]]   # the first extreme of each bucket
        keep[at[first]] = True
    if bad.any():
        near = np.flatnonzero(bad)
        keep[near] = True
        keep[np.maximum(near - 1, 0)] = True
        keep[np.minimum(near + 1, n - 1)] = True
    return np.flatnonzero(keep)


def plot(ax, x, y, *fmt, **kwargs) -> list:
    """``ax.plot(x, y, *fmt, **kwargs)`` with each line thinned to the figure's pixels (`thin`).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The axes.
    x : array_like
        (n,) abscissae.
    y : array_like
        (n,) or (n, k) ordinates: one line per column, as ``ax.plot`` draws them.
    *fmt : str
        A format string ("--", "o").
    **kwargs
        Line properties.

    Returns
    -------
    list of matplotlib.lines.Line2D
        The lines.
    """
    x = np.asarray(x)
    y = np.asarray(y)
    fig = ax.get_figure()
    buckets = max(1, int(BUCKETS_PER_PIXEL * fig.get_figwidth() * fig.dpi))
    columns = y.reshape(y.shape[0], -1) if y.ndim > 1 else y[:, None]
    lines = []
    for j in range(columns.shape[1]):
        keep = thin(x, columns[:, j], buckets)
        lines += ax.plot(x[keep], columns[keep, j], *fmt, **kwargs)
    return lines


def sub(text) -> str:
    """``text`` (digits and + - = ( )) as Unicode subscripts: ``"e" + sub(1)`` is "e₁"."""
    return str(text).translate(_SUB)


def sup(text) -> str:
    """``text`` (digits and + - = ( )) as Unicode superscripts: ``"10" + sup(-3)`` is "10⁻³"."""
    return str(text).translate(_SUP)


def _power(v: float, pos=None) -> str:
    """A log axis's tick label: 10ⁿ at a power of ten, m×10ⁿ between."""
    if not np.isfinite(v) or v <= 0:
        return ""
    e = int(np.floor(np.log10(v) + 1e-9))
    m = v / 10.0 ** e
    return "10" + sup(e) if abs(m - 1.0) < 1e-6 else f"{m:.2g}×10" + sup(e)


class _Decades(LogLocator):
    """Ticks at powers of ten, as matplotlib's; when fewer than two of them are in view, at 1, 2
    and 5 times them, and when still fewer, evenly spaced (a narrow range keeps labelled ticks)."""

    def tick_values(self, vmin, vmax):
        lo, hi = sorted((vmin, vmax))
        for ticks in (super().tick_values(vmin, vmax), LogLocator(base=10.0, subs=(1.0, 2.0, 5.0)).tick_values(vmin, vmax)):
            if np.count_nonzero((ticks >= lo * (1 - 1e-9)) & (ticks <= hi * (1 + 1e-9))) >= 2:
                return ticks
        return MaxNLocator(5).tick_values(lo, hi)


def log_axis(ax, axis: str = "y") -> None:
    """Put one axis of ``ax`` on a log scale with labelled ticks at powers of ten (10⁻³, plain
    text) and no minor ticks: on the many decades these figures span, the unlabelled minor ticks
    and their grid lines crowd the axis and cost most of its drawing time.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The axes.
    axis : {"x", "y"}, default "y"
        Which axis.
    """
    (ax.set_xscale if axis == "x" else ax.set_yscale)("log")
    a = ax.xaxis if axis == "x" else ax.yaxis
    a.set_major_locator(_Decades(base=10.0))
    a.set_major_formatter(FuncFormatter(_power))
    a.set_minor_locator(NullLocator())


def margins(fig, left: float, right: float, bottom: float, top: float, wgap: float = 0.0, hgap: float = 0.0) -> None:
    """Fixed margins around a figure's grid of axes and gaps between them, in inches: for a figure
    whose labels do not depend on the data, the layout ``tight_layout`` would find, without
    measuring every label again (a third of such a figure's drawing time).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (its axes on one grid).
    left, right, bottom, top : float
        Margins, inches.
    wgap, hgap : float, default 0
        Space between columns and between rows, inches.
    """
    w, h = fig.get_size_inches()
    rows, cols = fig.axes[0].get_subplotspec().get_gridspec().get_geometry()
    aw = (w - left - right - (cols - 1) * wgap) / cols
    ah = (h - top - bottom - (rows - 1) * hgap) / rows
    fig.subplots_adjust(left=left / w, right=1 - right / w, bottom=bottom / h, top=1 - top / h,
                        wspace=wgap / aw, hspace=hgap / ah)


def tight_layout(fig) -> None:
    """``fig.tight_layout()``: the same layout, with the ticks of each axis placed once.

    tight_layout measures each axes' decorations several times over (its tick labels, again to
    place the axis label beside them, again to place the title above them), and each time
    matplotlib locates, formats and places every tick of the axis anew, although nothing moves
    until the layout is applied. Here the ticks each axis places first serve every later
    measurement of the same pass (measured: 0.03 s less over the paper run's five figures, 0.73 s
    against 0.76 s, 0.015 s of it on Fig. 6); the figure is drawn afterwards with its ticks
    placed for the final layout. Should matplotlib rename the method that places an axis's
    ticks, this is ``fig.tight_layout()`` unchanged.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    """
    axes = [axis for ax in fig.axes for axis in (ax.xaxis, ax.yaxis) if callable(getattr(axis, "_update_ticks", None))]
    for axis in axes:
        axis._update_ticks = _once(axis._update_ticks)
    try:
        fig.tight_layout()
    finally:
        for axis in axes:
            vars(axis).pop("_update_ticks", None)


def _once(place):
    """``place``, called at most once: its first answer is every later call's."""
    answer = []

    def placed():
        if not answer:
            answer.append(place())
        return answer[0]

    return placed
