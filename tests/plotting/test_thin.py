"""Long lines are thinned to what the figure's pixels can show: of every pixel-column bucket the
first and the last point, the smallest and the largest value are kept (so peaks, steps and the
envelope of an oscillation stay), gaps stay where they were, and the drawing looks the same."""

from __future__ import annotations

import numpy as np
import pytest

from adaptfuzz.plotting import _figure
from adaptfuzz.plotting._figure import thin


def _buckets(x, buckets):
    """The points of each bucket, by a plain loop: point i is in column
    floor((x_i - x_0) * buckets / (x_last - x_0)), the last column closed."""
    scale = buckets / (x[-1] - x[0])
    cols = [min(int((v - x[0]) * scale), buckets - 1) for v in x]
    out = {}
    for i, c in enumerate(cols):
        out.setdefault(c, []).append(i)
    return [np.array(v) for v in out.values()]


def _lines():
    rng = np.random.default_rng(7)
    t = np.linspace(0.0, 20.0, 20_001)
    yield "random walk", t, np.cumsum(rng.standard_normal(t.size))
    yield "noise", t, rng.standard_normal(t.size)
    yield "decaying oscillation", t, np.exp(-t) * np.sin(40 * t)
    yield "steps and plateaus", t, np.floor(t / 3.0) + (t > 10.0)
    yield "uneven time", np.sort(rng.uniform(0, 5, 9_000)), rng.standard_normal(9_000)
    yield "spike", t, np.where(np.arange(t.size) == 12_345, 1e3, 0.0)


@pytest.mark.parametrize("name, x, y", list(_lines()), ids=[n for n, *_ in _lines()])
@pytest.mark.parametrize("buckets", [1, 7, 100, 1_000])
def test_every_bucket_keeps_its_first_last_smallest_and_largest_point(name, x, y, buckets):
    keep = thin(x, y, buckets)
    assert np.all(np.diff(keep) > 0) and keep[0] == 0 and keep[-1] == x.size - 1
    kept = set(keep.tolist())
    for idx in _buckets(x, buckets):
        assert idx[0] in kept and idx[-1] in kept, name
        values = y[sorted(kept.intersection(idx.tolist()))]
        assert values.min() == y[idx].min() and values.max() == y[idx].max(), name
    assert keep.size <= 4 * buckets
    assert y[keep].min() == y.min() and y[keep].max() == y.max()


def test_it_thins_a_long_line_to_a_few_points_a_bucket():
    t = np.linspace(0.0, 1.0, 100_001)
    assert thin(t, np.sin(30 * t), 500).size <= 4 * 500


def test_gaps_stay_with_their_ends():
    t = np.linspace(0.0, 10.0, 10_001)
    y = np.sin(t)
    gaps = [2_000, 2_001, 7_777]
    y[gaps] = np.nan
    y[5_000] = np.inf
    keep = set(thin(t, y, 50).tolist())
    for i in gaps + [5_000]:
        assert {i - 1, i, i + 1} <= keep


@pytest.mark.parametrize("x, y", [
    (np.linspace(0, 1, 100), np.zeros(100)),                       # short: nothing to gain
    (np.r_[np.linspace(0, 1, 5_000), np.linspace(0, 1, 5_000)], np.ones(10_000)),   # x not sorted
    (np.r_[np.linspace(0, 1, 9_999), np.nan], np.ones(10_000)),    # x not finite
    (np.zeros(10_000), np.arange(10_000.0)),                       # no x range
])
def test_a_line_it_cannot_thin_is_kept_whole(x, y):
    np.testing.assert_array_equal(thin(x, y, 100), np.arange(x.size))


def _pixels(thinned: bool, log: bool):
    rng = np.random.default_rng(3)
    t = np.linspace(0.0, 20.0, 40_001)
    y = np.abs(np.cumsum(rng.standard_normal(t.size)) * 1e-3 + 1e-2 * np.sin(3 * t)) + 1e-6
    fig, ax = _figure.subplots(figsize=(6, 3))
    if log:
        ax.set_yscale("log")
    if thinned:
        _figure.plot(ax, t, y, lw=1.0)
    else:
        ax.plot(t, y, lw=1.0)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba())[..., :3].astype(int)


@pytest.mark.parametrize("log", [False, True])
def test_a_thinned_line_looks_the_same(log):
    full, thinned = _pixels(False, log), _pixels(True, log)
    diff = np.abs(full - thinned).max(axis=2)
    # the same axes and ticks (the data limits are kept); the line's pixels differ only in the
    # antialiasing of its edges, where a dense line's many overlapping segments darken a pixel more
    assert np.count_nonzero(diff) / diff.size < 0.03
    assert np.count_nonzero(diff > 96) / diff.size < 0.005
    assert diff.mean() < 1.0
