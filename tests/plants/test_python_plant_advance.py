"""A Python plant that advances itself over a control period (``PythonPlant(..., advance=...)``, the home of
co-simulation plants): the sampled-data loop calls it once per period with u and d held, in place of its RK4 on f;
the continuous mode integrates f; its errors leave simulate as those of f do."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import adaptfuzz
from adaptfuzz import Experiment, ParameterError, _core


class Rk4Pendulum:
    """The native pendulum stepped by one RK4 step per call, in the loop's order of operations, with d held:
    what a co-simulation unit with a fixed-step RK4 solver does. Records its calls."""

    def __init__(self):
        self.plant = Experiment.load("paper").built.plant.plant
        self.calls = []

    def f(self, t, x, u, d):
        return self.plant.derivative(x, u, t, d)

    def __call__(self, t, x, u, d, h):
        self.calls.append((t, u, d, h))
        x = np.asarray(x, dtype=float)
        k1 = self.f(t, x, u, d)
        k2 = self.f(t + 0.5 * h, x + 0.5 * h * k1, u, d)
        k3 = self.f(t + 0.5 * h, x + 0.5 * h * k2, u, d)
        k4 = self.f(t + h, x + h * k3, u, d)
        return x + h / 6.0 * (k1 + 2.0 * (k2 + k3) + k4)


def stepping(step):
    return _core.PythonPlant(step.f, dim=2, tracked=[0, 1], bounds=[(0, np.pi / 2)], advance=step)


def run_with(exp: Experiment, plant):
    """``exp`` with its plant replaced by ``plant`` (the other core objects as built)."""
    b = exp.built
    return adaptfuzz.simulate(plant=plant, controller=b.controller.controller, reference=b.reference, settings=b.settings,
                              x0=b.x0, disturbance=b.disturbance, sensor=b.sensor, actuator=b.actuator,
                              steady_from=b.steady_from)


@pytest.fixture(scope="module")
def paper():
    return Experiment.load("paper").with_overrides({"simulation.t_end": 2.0, "metrics.steady_from": 1.0})


def test_without_a_disturbance_the_self_stepping_plant_gives_the_native_run_bit_for_bit(paper):
    cfg = dict(paper.config)
    cfg.pop("disturbance")
    exp = Experiment.from_dict(cfg, paper.source)
    step = Rk4Pendulum()
    run = run_with(exp, stepping(step))
    native = adaptfuzz.simulate(exp)
    assert run.status == native.status == "ok"
    np.testing.assert_array_equal(run.x, native.x)
    np.testing.assert_array_equal(run.u, native.u)
    # one call per control period, over Ts, with the period's u
    assert len(step.calls) == len(native.t) - 1
    np.testing.assert_array_equal([c[0] for c in step.calls], native.t[:-1])
    np.testing.assert_array_equal([c[1] for c in step.calls], native.u[:-1])
    assert {c[3] for c in step.calls} == {1e-3} and {c[2] for c in step.calls} == {0.0}


def test_the_disturbance_is_sampled_at_the_period_start_and_held(paper):
    step = Rk4Pendulum()
    run = run_with(paper, stepping(step))
    d = paper.built.disturbance
    np.testing.assert_array_equal([c[2] for c in step.calls], [d.value(t)[0] for t in run.t[:-1]])
    # the native loop evaluates d at the RK4 stages: the runs differ, by the disturbance's sampling only
    native = adaptfuzz.simulate(paper)
    gap = np.max(np.abs(run.x - native.x))
    assert 0 < gap < 1e-4, gap
    assert run.metrics["rms_e1_steady"] == pytest.approx(native.metrics["rms_e1_steady"], rel=1e-3)


def test_the_substeps_do_not_apply_and_the_continuous_mode_integrates_f(paper):
    step = Rk4Pendulum()
    one = run_with(paper, stepping(step))
    four = run_with(paper.with_overrides({"simulation.substeps": 4}), stepping(Rk4Pendulum()))
    np.testing.assert_array_equal(one.x, four.x)
    cont = paper.with_overrides({"simulation.mode": "continuous"})
    step = Rk4Pendulum()
    run = run_with(cont, stepping(step))
    assert step.calls == []
    np.testing.assert_array_equal(run.x, adaptfuzz.simulate(cont).x)


def failing_step(t, x, u, d, h):
    if t > 0.5:
        raise KeyError("boom")
    return [x[0] + h * x[1], x[1] + h * u]


def short_step(t, x, u, d, h):
    return [x[0]]


def f(t, x, u, d):
    return [x[1], u]


def _run(advance):
    plant = _core.PythonPlant(f, dim=2, advance=advance)
    return adaptfuzz.simulate(plant=plant, controller=_core.Pid(kp=1.0), reference=_core.Signal.constant(0.0),
                              x0=[0.1, 0.0], settings=_core.Settings(ts=0.01, t_end=1.0, tracked=[0]))


def test_its_errors_leave_simulate():
    with pytest.raises(KeyError, match="boom"):
        _run(failing_step)
    with pytest.raises(ParameterError, match=r"^PythonPlant\(f\)\.advance: must return 2 numbers \(dim\), got 1$"):
        _run(short_step)
    with pytest.raises(ParameterError, match=r"^advance: must be None or callable as advance\(t, x, u, d, h\)$"):
        _core.PythonPlant(f, dim=2, advance=3.0)


def test_it_pickles_with_its_advance():
    plant = _core.PythonPlant(f, dim=2, advance=failing_step)
    again = pickle.loads(pickle.dumps(plant))
    assert again == plant and again.advance is failing_step and plant.arguments["advance"] is failing_step
    assert _core.PythonPlant(f, dim=2).advance is None
