"""python-control interop: plants and controllers as python-control systems, the paper's loop
closed in python-control equal to adaptfuzz's at the samples, python-control systems as plants."""

import sys
import types

import numpy as np
import pytest

ct = pytest.importorskip("control", reason="python-control is not installed (pip install 'adaptfuzz[control]')")

import adaptfuzz
from adaptfuzz import ConfigError, Experiment, design
from adaptfuzz._core import CartPole, CompanionPlant, DcMotor, Pendulum, Settings, Signal, StribeckFriction
from adaptfuzz.interop import control as afc

PLANTS = [Pendulum(mc=1.0, mp=0.1, l=0.5, friction=StribeckFriction(fc=0.01, fv=0.005, fs=0.005, vs=0.1)),
          CartPole(mc=1.0, mp=0.1, l=0.5), DcMotor(), CompanionPlant(a=[-1.0, 0.5], functions=["sin", "identity"], b=-2.0)]


@pytest.mark.parametrize("plant", PLANTS, ids=lambda p: type(p).__name__)
def test_plant_system_is_the_plants_derivative(plant):
    sys_ = plant.to_nlsys()
    assert isinstance(sys_, ct.NonlinearIOSystem) and sys_.isctime()
    assert sys_.input_labels == ["u", "d"] and sys_.nstates == sys_.noutputs == plant.dim
    x = np.linspace(0.1, 0.4, plant.dim)
    np.testing.assert_array_equal(sys_.dynamics(0.3, x, [1.5, -0.2]), plant.derivative(x, 1.5, 0.3, -0.2))
    np.testing.assert_array_equal(sys_.output(0.3, x, [1.5, -0.2]), x)


def test_plant_parameters_are_named_and_used():
    p = Pendulum(mc=1.0, mp=0.1, l=0.5)
    sys_ = p.to_nlsys()
    assert set(sys_.params) == {"mc", "mp", "l", "g"}
    x = [0.2, 0.1]
    np.testing.assert_array_equal(sys_.dynamics(0.0, x, [1.0, 0.0], params={"mp": 0.3}),
                                  Pendulum(mc=1.0, mp=0.3, l=0.5).derivative(x, 1.0))


def test_controller_system_steps_as_the_controller_and_may_be_called_again():
    c = Experiment.load("paper").built.controller.controller
    sys_ = c.to_nlsys(1e-3)
    assert sys_.isdtime() and sys_.dt == 1e-3 and sys_.nstates == 25 and sys_.input_labels == ["e[0]", "e[1]"]
    ref = Experiment.load("paper").built.controller.controller
    x = np.asarray(sys_.x0)
    for e in ([0.1, -0.2], [0.05, 0.3], [-0.2, 0.0]):
        u = sys_.output(0.0, x, e)
        assert sys_.output(0.0, x, e)[0] == u[0]                 # a repeated call changes nothing
        x = sys_.dynamics(0.0, x, e)
        assert u[0] == ref.step(e, ts=1e-3)
        np.testing.assert_array_equal(x, ref.theta)
    np.testing.assert_array_equal(c.theta, c.theta0)             # the controller itself never stepped


def test_controller_system_refuses_what_it_cannot_hold():
    with pytest.raises(ConfigError, match="ts: must be > 0"):
        Experiment.load("paper").built.controller.controller.to_nlsys(0.0)
    exp = Experiment.load("paper").with_overrides({"controller.modification": {"type": "dead-zone", "width": 0.01, "tau_f": 0.1}})
    with pytest.raises(ConfigError, match="controller.modification.tau_f: the filtered dead zone keeps a filter state"):
        exp.built.controller.controller.to_nlsys(1e-3)


@pytest.mark.slow
def test_the_paper_loop_in_python_control_matches_simulate():
    exp = Experiment.load("paper")
    loop, T, X0 = afc.experiment_loop(exp)
    resp = ct.input_output_response(loop, T, 0, X0)
    r = adaptfuzz.simulate(exp)
    assert r.ok and len(r.t) == T.size == 20001
    np.testing.assert_allclose(resp.outputs[:2].T, r.x, rtol=0, atol=1e-8)
    np.testing.assert_allclose(resp.outputs[2], r.u, rtol=0, atol=1e-8)
    np.testing.assert_allclose(resp.states[2:].T, r.theta, rtol=0, atol=1e-8)


def test_a_python_control_system_is_a_plant_in_python_and_in_toml(monkeypatch):
    exp = Experiment.load("paper").with_overrides({"simulation.t_end": 2.0, "metrics.steady_from": 1.0})
    core = adaptfuzz.simulate(exp)
    system = exp.built.plant.plant.to_nlsys()
    b = exp.built
    r = adaptfuzz.simulate(plant=afc.as_plant(system), controller=b.controller.controller, reference=b.reference,
                           settings=b.settings, x0=b.x0, disturbance=b.disturbance, steady_from=1.0)
    np.testing.assert_array_equal(r.x, core.x)     # the same derivative, through the Python callback
    monkeypatch.setitem(sys.modules, "my_systems", types.SimpleNamespace(PENDULUM=system))
    toml = exp.with_overrides({"plant": {"type": "python-control", "system": "my_systems:PENDULUM", "angles": []}})
    np.testing.assert_array_equal(adaptfuzz.simulate(toml).x, core.x)


def test_a_state_space_plant_and_its_errors():
    a = np.array([[0.0, 1.0], [2.0, -0.5]])
    b = np.array([[0.0], [1.5]])
    ss = ct.ss(a, b, np.eye(2), np.zeros((2, 1)))
    twin = CompanionPlant(a=[2.0, -0.5], functions=["identity", "identity"], b=1.5)
    c = adaptfuzz.build_controller(theta0="zeros", gamma=500.0)
    s = Settings(ts=1e-3, t_end=3.0, tracked=[0, 1])
    kw = dict(reference=Signal.sine(amplitude=0.2), settings=s, x0=[0.1, 0.0], steady_from=1.0)
    np.testing.assert_allclose(adaptfuzz.simulate(plant=afc.as_plant(ss), controller=c, **kw).x,
                               adaptfuzz.simulate(plant=twin, controller=c, **kw).x, rtol=0, atol=1e-12)
    with pytest.raises(ConfigError, match=r"system: must be a continuous-time system \(dt = 0\), got dt = 0.1"):
        afc.as_plant(ct.ss(a, b, np.eye(2), np.zeros((2, 1)), dt=0.1))
    with pytest.raises(ConfigError, match="paper.toml: plant.system: cannot import 'no_such_module:X'"):
        Experiment.load("paper").with_overrides({"plant": {"type": "python-control", "system": "no_such_module:X"}})


def test_design_on_state_space_objects():
    # one implementation: the interop names are adaptfuzz.design's functions (tests/test_design.py)
    assert (afc.linearise, afc.lqr, afc.place) == (design.statespace, design.lqr, design.place)
    p = Pendulum(mc=1.0, mp=0.1, l=0.5)
    ss = afc.linearise(p)
    a, b = design.linearise(p)
    np.testing.assert_array_equal(ss.A, a)
    np.testing.assert_array_equal(ss.B, b)
    np.testing.assert_allclose(afc.lqr(ss, [100.0, 1.0], 0.01), np.ravel(ct.lqr(ss, np.diag([100.0, 1.0]), 0.01)[0]), rtol=1e-9)
    k = afc.place(ss, [-3.0, -4.0])
    np.testing.assert_allclose(np.sort(np.linalg.eigvals(a - b @ k[None, :]).real), [-4.0, -3.0], atol=1e-9)


def test_the_theorem1_controller_reads_the_reference_and_its_loop_matches_too():
    exp = Experiment.load("theorem1").with_overrides({"simulation.mode": "sampled", "simulation.t_end": 2.0,
                                                      "metrics.steady_from": 1.0})
    c = exp.built.controller.controller
    sys_ = c.to_nlsys(1e-3)
    assert sys_.input_labels == ["e[0]", "e[1]", "r[0]", "r[1]", "r[2]"] and sys_.nstates == 3
    loop, T, X0 = afc.experiment_loop(exp)
    resp = ct.input_output_response(loop, T, 0, X0)
    r = adaptfuzz.simulate(exp)
    assert r.ok
    np.testing.assert_allclose(resp.outputs[:2].T, r.x, rtol=0, atol=1e-8)
    np.testing.assert_allclose(resp.outputs[2], r.u, rtol=0, atol=1e-8)
    np.testing.assert_allclose(resp.states[2:].T, r.theta, rtol=0, atol=1e-8)
    with pytest.raises(ConfigError, match="controller: Pid has no python-control form"):
        afc.controller_system(adaptfuzz.build_controller(type="pid", kp=1.0), 1e-3)
    with pytest.raises(ConfigError, match="simulation.mode: a python-control loop is the sampled-data loop"):
        afc.experiment_loop("theorem1")


def test_python_control_plants_run_in_batches_as_one_by_one(monkeypatch):
    # the path of Monte Carlo studies: simulate_many over experiments with a python-control plant
    monkeypatch.setitem(sys.modules, "my_batch_systems", types.SimpleNamespace(P=Pendulum(mc=1.0, mp=0.1, l=0.5).to_nlsys()))
    base = Experiment.load("paper").with_overrides({"simulation.t_end": 1.0, "metrics.steady_from": 0.5,
                                                    "plant": {"type": "python-control", "system": "my_batch_systems:P"}})
    exps = [base.with_overrides({"controller.seed": s}) for s in (1, 2, 3)]
    many = adaptfuzz.simulate_many(exps)
    for e, r in zip(exps, many):
        np.testing.assert_array_equal(r.x, adaptfuzz.simulate(e).x)
    assert not np.array_equal(many[0].x, many[1].x)


def test_state_labels_are_the_plant_state_names_both_ways():
    system = afc.plant_system(Pendulum())
    assert list(system.state_labels) == ["angle", "angular_velocity"]
    assert afc.as_plant(system).state_names == ["angle", "angular_velocity"]
