"""Every core object and every error pickles and unpickles to an equal object; controllers carry
their running Theta-hat across a pickle, so that a controller pickled mid-run resumes identically;
and plants and controllers cross a process pool."""

from __future__ import annotations

import concurrent.futures
import inspect
import multiprocessing
import pickle

import numpy as np
import pytest

from adaptfuzz import Experiment, _core, errors


def _fls():
    return _core.GridFls([_core.TriangularPartition.uniform(3, 1.0), _core.TriangularPartition([-1.0, 0.0, 2.0])])


def _fis():
    terms = [{"name": n, "kind": "Triangle", "params": p} for n, p in
             [("N", [-2.0, -1.0, 0.0]), ("Z", [-1.0, 0.0, 1.0]), ("P", [0.0, 1.0, 2.0])]]
    return _core.FuzzySystem({
        "name": "one",
        "inputs": [{"name": "e", "range": (-1.0, 1.0), "terms": terms}],
        "outputs": [{"name": "u", "range": (-5.0, 5.0), "defuzzifier": "WeightedAverage", "terms": [{"name": c, "kind": "Constant", "params": [v]}
                                                                  for c, v in [("a", -1.0), ("b", 0.0), ("c", 1.0)]]}],
        "rule_blocks": [{"rules": ["if e is N then u is a", "if e is Z then u is b", "if e is P then u is c"]}],
    })


def _fis2():
    """Two inputs (e, de), three rules on each: for the estimator, which needs n >= 2."""
    terms = [{"name": n, "kind": "Triangle", "params": p} for n, p in
             [("N", [-2.0, -1.0, 0.0]), ("Z", [-1.0, 0.0, 1.0]), ("P", [0.0, 1.0, 2.0])]]
    return _core.FuzzySystem({
        "name": "two",
        "inputs": [{"name": "e", "range": (-1.0, 1.0), "terms": terms}, {"name": "de", "range": (-1.0, 1.0), "terms": terms}],
        "outputs": [{"name": "u", "range": (-5.0, 5.0), "defuzzifier": "WeightedAverage", "terms": [{"name": c, "kind": "Constant", "params": [v]}
                                                                  for c, v in [("a", -1.0), ("b", 0.0), ("c", 1.0)]]}],
        "rule_blocks": [{"conjunction": "AlgebraicProduct", "disjunction": "AlgebraicSum", "rules": [
            "if e is N and de is N then u is a", "if e is Z then u is b", "if e is P or de is P then u is c"]}],
    })


def _afc(**kw):
    return _core.AdaptiveFuzzyController(fls=_fls(), p=[[2.0, 0.5], [0.5, 1.0]], b_hat=1.5, gamma=[100.0] * 9,
                                         theta0=np.linspace(-1, 1, 9), **kw)


def _lqr():
    return _core.Lqr(gains=[3.0, 1.0], setpoint=[0.0, 0.0], angles=[0], u0=0.5, feedforward=[0.1, 0.2, 0.0])


def _built(name):
    return Experiment.load(name).built.controller.controller


FRICTION = dict(fc=0.1, fv=0.05, fs=0.02, vs=0.1)

# one example per class of adaptfuzz._core (a class added without an entry fails test_every_class_is_covered)
EXAMPLES = {
    "StribeckFriction": lambda: _core.StribeckFriction(**FRICTION),
    "TanhFriction": lambda: _core.TanhFriction(**FRICTION, eps=1e-3),
    "LuGreFriction": lambda: _core.LuGreFriction(**FRICTION, sigma0=1e4, sigma1=5.0),
    "Pendulum": lambda: _core.Pendulum(mp=0.2, friction=_core.TanhFriction(**FRICTION, eps=1e-2)),
    "CartPole": lambda: _core.CartPole(wheel_friction=_core.StribeckFriction(**FRICTION),
                                       hinge_friction=_core.LuGreFriction(**FRICTION, sigma0=10.0), track=3.0),
    "DcMotor": lambda: _core.DcMotor(la=0.0, mgl=0.05, friction=_core.StribeckFriction(**FRICTION)),
    "CompanionPlant": lambda: _core.CompanionPlant(a=[1.0, -0.5], functions=["sin", "cube"], b=2.0),
    "PythonPlant": lambda: _core.PythonPlant(np.polyval, dim=2),
    "Modification": lambda: _core.Modification.box_projection(lower=-3.0, upper=[1.0, 2.0]),
    "Estimator": lambda: _core.Estimator.high_gain(epsilon=0.01, alpha=[3.0, 2.0]),
    "TriangularPartition": lambda: _core.TriangularPartition([-1.0, -0.2, 0.5, 1.0]),
    "GridFls": _fls,
    "Variable": lambda: _fis().inputs[0],
    "FuzzySystem": _fis,
    "AdaptiveFuzzyController": lambda: _afc(modification=_core.Modification.dead_zone(width=0.01, tau_f=0.02)),
    "RegressorAdaptiveController": lambda: _core.RegressorAdaptiveController(
        functions=["sin", "identity"], gains=[2.0, 3.0], p=[[2.0, 0.5], [0.5, 1.0]], b_hat=1.0, gamma=[1.0, 2.0, 3.0],
        theta0=[0.1, 0.2, 0.3], modification=_core.Modification.sigma(sigma=0.1), true_parameters=[1.0, 2.0, 3.0]),
    "AdaptiveGeneralController": lambda: _core.AdaptiveGeneralController(system=_fis(), p=[[1.0]], b_hat=1.0, gamma=2.0),
    "Pid": lambda: _core.Pid(kp=10.0, ki=2.0, kd=1.0, u_max=20.0),
    "Lqr": _lqr,
    "SlidingMode": lambda: _core.SlidingMode(lambda_=[2.0], k=5.0, phi=0.1, b_hat=1.5),
    "FeedbackLinearization": lambda: _core.FeedbackLinearization(model=_core.Pendulum(), gains=[25.0, 10.0]),
    "WangController": lambda: _built("wang"),
    "Hybrid": lambda: _core.Hybrid(adaptive=_afc(), linear=_core.Lqr(gains=[3.0, 1.0])),
    "SwingUp": lambda: _built("swingup"),
    "Signal": lambda: _core.Signal.sine(amplitude=0.5, omega=2.0) + _core.Signal.step(time=1.0, after=2.0)
    + _core.Signal.constant(0.1),
    "Settings": lambda: _core.Settings(ts=0.01, t_end=2.0, tracked=[0, 1], substeps=4, bounds=[(0, 3.0)],
                                       mode="continuous", theta_every=5, wrap=[0]),
    "Sensor": lambda: _core.Sensor(noise_std=[0.01, 0.0], quantum=[1e-3, 0.0], seed=7),
    "Actuator": lambda: _core.Actuator(saturation=25.0, rate_limit=1e3, delay=2),
    "Rohrs": lambda: _core.Rohrs(k=1.5, unmodelled=False),
    "Duffing": lambda: _core.Duffing(gamma=0.3),
    "VanDerPol": lambda: _core.VanDerPol(mu=2.0),
    "Maglev": lambda: _core.Maglev(m=0.08),
    "FlexibleJoint": lambda: _core.FlexibleJoint(k=30.0),
    "Mrac": lambda: _core.Mrac(gains=[2.0, 3.0], p=[[1.25, 0.25], [0.25, 0.25]], gamma=2.0, theta0=[0.1, 0.2, 0.3], sigma=0.1,
                               radius=5.0),
    "L1Controller": lambda: _core.L1Controller(gains=[2.0, 3.0], p=[[1.25, 0.25], [0.25, 0.25]], gamma=100.0, theta0=[0.0, 0.0, 0.0, 1.0],
                                               theta_bound=5.0, sigma_bound=5.0, omega_bounds=(0.5, 2.0), bandwidth=10.0),
    "RbfNetworkController": lambda: _core.RbfNetworkController(centres=[[-1.0, 1.0], [0.0]], widths=[1.0, 1.0], gains=[2.0, 3.0],
                                                               p=[[1.25, 0.25], [0.25, 0.25]], gamma=2.0, theta0=[0.5, 0.1, 0.2], k_d=1.0,
                                                               modification=_core.Modification.sigma(sigma=0.1)),
    "WangIndirectController": lambda: _core.WangIndirectController(centres=[[-1.0, 1.0], [0.0]], widths=[1.0, 1.0], gains=[2.0, 3.0],
                                                                   p=[[1.25, 0.25], [0.25, 0.25]], gamma_f=10.0, gamma_g=1.0, f_bound=5.0,
                                                                   g_bounds=(0.5, 2.0), theta0=[0.0, 0.1, 1.0, 1.5]),
    "ObserverFuzzyController": lambda: _core.ObserverFuzzyController(centres=[[-1.0, 1.0], [0.0]], widths=[1.0, 1.0], p=[[2.0, 0.5], [0.5, 1.0]],
                                                                     gamma=10.0, theta0=[0.1, -0.1], observer_gains=[20.0, 100.0], b0=1.0),
}
BASES = {"Plant", "Controller"}   # abstract: no constructor, reached through their subclasses


def _classes():
    """The core's classes but its errors (which `test_every_error_class_pickles` covers)."""
    return {n for n, c in inspect.getmembers(_core, inspect.isclass) if not n.startswith("_") and not issubclass(c, BaseException)}


def test_every_class_is_covered():
    assert _classes() == set(EXAMPLES) | BASES
    for name in BASES:
        with pytest.raises(TypeError):
            getattr(_core, name)()


@pytest.mark.parametrize("name", sorted(EXAMPLES))
def test_pickles_to_an_equal_object(name):
    obj = EXAMPLES[name]()
    assert type(obj) is getattr(_core, name)
    for protocol in (2, pickle.HIGHEST_PROTOCOL):
        back = pickle.loads(pickle.dumps(obj, protocol=protocol))
        assert type(back) is type(obj)
        assert back == obj and not (back != obj)
        if type(obj).__repr__ is not object.__repr__:
            assert repr(back) == repr(obj)
    assert obj == EXAMPLES[name]()          # equality by value, not identity
    with pytest.raises(TypeError):
        hash(obj)


def test_different_arguments_are_unequal():
    assert _core.Pendulum() != _core.Pendulum(mp=0.2)
    assert _core.Pendulum() != _core.CartPole()
    assert _core.Signal.constant(1.0) != _core.Signal.constant(2.0)
    assert _core.TriangularPartition.uniform(3, 1.0) != _core.TriangularPartition([-1.0, 0.0, 1.0])  # one is uniform
    assert _core.Pid(kp=1.0) != _core.Pid(kp=2.0)
    assert _core.Pendulum() != "Pendulum()"


def test_default_pendulum_pickles():
    p = pickle.loads(pickle.dumps(_core.Pendulum()))
    assert p == _core.Pendulum() and p.arguments == {"mc": 1.0, "mp": 0.1, "l": 0.5, "g": 9.8, "friction": None}
    np.testing.assert_array_equal(p.derivative([0.1, 0.2], 1.0), _core.Pendulum().derivative([0.1, 0.2], 1.0))


def test_arguments_are_a_copy():
    c = _core.Lqr(gains=[3.0, 1.0])
    c.arguments["gains"].append(5.0)
    assert c.arguments["gains"] == [3.0, 1.0]


def _errors(k):
    """A sampled-data tracking error sequence."""
    return [0.3 * np.sin(0.7 * k), 0.2 * np.cos(0.3 * k)]


RESUMING = {
    "AdaptiveFuzzyController": lambda: _afc(modification=_core.Modification.sigma(sigma=0.1)),
    "RegressorAdaptiveController": EXAMPLES["RegressorAdaptiveController"],
    "AdaptiveGeneralController": lambda: _core.AdaptiveGeneralController(system=_fis(), p=[[1.0]], b_hat=1.0, gamma=2.0),
    "Pid": EXAMPLES["Pid"],
    "Hybrid": EXAMPLES["Hybrid"],
    "WangController": EXAMPLES["WangController"],
    "SlidingMode": EXAMPLES["SlidingMode"],
    "Lqr": _lqr,
}


def _resume(make):
    """Step a controller, pickle it, step both on: (original, copy, pairs of outputs after the pickle)."""
    a = make()
    n = len(a.arguments["p"]) if "p" in a.arguments else 2
    ref = [0.0] * (n + 1)
    for k in range(40):
        a.step(_errors(k)[:n], ts=0.01, t=0.01 * k, reference=ref)
    b = pickle.loads(pickle.dumps(a))
    assert b == a
    np.testing.assert_array_equal(b.theta, a.theta)
    outs = []
    for k in range(40, 80):
        e = _errors(k)[:n]
        outs.append((a.step(e, ts=0.01, t=0.01 * k, reference=ref), b.step(e, ts=0.01, t=0.01 * k, reference=ref)))
    return a, b, outs


@pytest.mark.parametrize("name", sorted(RESUMING))
def test_a_controller_pickled_mid_run_resumes_identically(name):
    a, b, outs = _resume(RESUMING[name])
    assert [x for x, _ in outs] == [y for _, y in outs]
    np.testing.assert_array_equal(b.theta, a.theta)
    if a.theta.size:
        assert not np.array_equal(a.theta, RESUMING[name]().theta)   # it did adapt, and the copy followed
    b.reset()
    np.testing.assert_array_equal(b.theta, RESUMING[name]().theta)


def test_the_filtered_dead_zone_resumes_identically():
    _, _, outs = _resume(lambda: _afc(modification=_core.Modification.dead_zone(width=0.01, tau_f=0.02)))
    assert [x for x, _ in outs] == [y for _, y in outs]


@pytest.mark.parametrize("make", [
    lambda: Experiment.load("paper-encoder").built.controller.controller,
    lambda: _afc(estimator=_core.Estimator.high_gain(epsilon=0.05)),
    lambda: _core.AdaptiveGeneralController(system=_fis2(), p=[[2.0, 0.5], [0.5, 1.0]], b_hat=1.0, gamma=2.0,
                                            estimator=_core.Estimator.difference(tau=0.02)),
], ids=["paper-encoder", "high-gain", "general-difference"])
def test_a_position_only_controller_resumes_identically(make):
    """The pickle carries the error estimator's memory (its last inputs and estimates): the copy's outputs are the
    original's to the bit; a controller given only the running Theta-hat restarts its estimate and differs."""
    a, b, outs = _resume(make)
    assert [x for x, _ in outs] == [y for _, y in outs]
    assert len(a.__reduce__()[2]["state"]) == 1 + 2 * 2   # the law's E1 filter, then 2 n values of memory
    fresh = make()
    fresh.__setstate__({"theta": a.theta})
    e = _errors(80)[:2]
    assert fresh.step(e, ts=0.01, t=0.8, reference=[0.0] * 3) != a.step(e, ts=0.01, t=0.8, reference=[0.0] * 3)


def test_a_swing_up_resumes_in_its_phase():
    """Between the switch (0.5 rad) and release (0.8 rad) angles the phase decides the output: a copy
    taken while balancing balances on, as the original does."""
    bal = _core.Lqr(gains=[1.0, 2.0, 30.0, 5.0], setpoint=[0.0] * 4, angles=[2])
    a = _core.SwingUp(model=_core.CartPole(), balance=bal)
    swinging = pickle.loads(pickle.dumps(a))
    a.step([0.3, 0.0], ts=0.01, y=[0.0, 0.0, 0.3, 0.0], reference=[0.0, 0.0, 0.0])   # within 0.5 rad: balancing
    b = pickle.loads(pickle.dumps(a))
    assert b == a and b != swinging
    y, e = [0.1, 0.0, 0.65, 0.2], [0.65, 0.2]
    u = [c.step(e, ts=0.01, y=y, reference=[0.0, 0.0, 0.0]) for c in (a, b, swinging)]
    assert u[0] == u[1] != u[2]
    with pytest.raises(errors.ParameterError, match=r"state: element 0 \(the phase\) must be 0 or 1, got 0.5"):
        b.__setstate__({"theta": [], "state": [0.5]})


def test_a_changed_controller_is_unequal_and_setstate_checks_the_length():
    a, b = _afc(), _afc()
    a.step([0.1, 0.2], ts=0.01)
    assert a != b
    with pytest.raises(errors.ParameterError, match="theta: must have 9 values, got 2"):
        b.__setstate__({"theta": [1.0, 2.0]})


def test_swing_up_balance_is_a_snapshot():
    bal = _core.Lqr(gains=[1.0, 2.0, 30.0, 5.0], angles=[2])
    s = _core.SwingUp(model=_core.CartPole(), balance=bal)
    assert s.arguments["balance"] == bal and s.arguments["balance"] is not bal


def test_python_plant_pickles_when_its_callable_does():
    p = pickle.loads(pickle.dumps(EXAMPLES["PythonPlant"]()))
    assert p.f is np.polyval and p.arguments["dim"] == 2
    with pytest.raises((pickle.PicklingError, AttributeError, TypeError)):
        pickle.dumps(_core.PythonPlant(lambda t, x, u, d: x, dim=2))


ERRORS = {
    errors.AdaptfuzzError: lambda: errors.AdaptfuzzError("something is wrong"),
    errors.ConfigError: lambda: errors.ConfigError("plant.mp", "must be > 0, got -1", "mine.toml"),
    errors.DesignError: lambda: errors.DesignError("poles", "must have negative real parts"),
    errors.FormatError: lambda: errors.FormatError("paper.fis", 12, "not a rule"),
    errors.ExportError: lambda: errors.ExportError("prefix", "must be a C identifier"),
}


def _parameter_error():
    with pytest.raises(errors.ParameterError) as info:
        _core.Pendulum(mp=-1.0)
    return info.value


def _error_classes():
    return {c for _, c in inspect.getmembers(errors, inspect.isclass) if issubclass(c, BaseException)}


def test_every_error_class_pickles():
    assert _error_classes() == set(ERRORS) | {errors.ParameterError}
    for cls, make in ERRORS.items():
        e = make()
        back = pickle.loads(pickle.dumps(e))
        assert type(back) is cls and str(back) == str(e) and back.args == e.args
        assert vars(back) == vars(e)


def test_the_core_s_errors_are_the_extension_s_and_a_parameter_error_made_in_python_pickles():
    assert errors.AdaptfuzzError is _core.AdaptfuzzError and errors.ParameterError is _core.ParameterError
    assert issubclass(errors.ParameterError, errors.AdaptfuzzError) and issubclass(errors.AdaptfuzzError, ValueError)
    for e, field, reason in ((errors.ParameterError("x: must be finite"), "", "x: must be finite"),
                             (errors.ParameterError("x: must be finite", "x", "must be finite"), "x", "must be finite"),
                             (errors.ParameterError("bad", field=None, reason=None), "", "bad")):
        assert (e.field, e.reason, e.args) == (field, reason, (str(e),))
        back = pickle.loads(pickle.dumps(e))
        assert type(back) is errors.ParameterError and (str(back), back.field, back.reason) == (str(e), field, reason)


def test_parameter_error_from_the_core_pickles():
    e = _parameter_error()
    assert (str(e), e.field, e.reason) == ("mp: must be > 0, got -1", "mp", "must be > 0, got -1")
    back = pickle.loads(pickle.dumps(e))
    assert type(back) is errors.ParameterError
    assert (str(back), back.field, back.reason) == (str(e), e.field, e.reason)


def _run_in_worker(plant, controller):
    """Simulate in a worker process and send back what it gives (the objects arrived by pickle)."""
    out = _core.simulate(plant=plant, controller=controller, reference=_core.Signal.sine(amplitude=0.2),
                         x0=[0.1, 0.0], settings=_core.Settings(ts=0.01, t_end=1.0, tracked=[0, 1]))
    return out["x"], out["theta_final"], controller.theta


def test_plant_and_controller_cross_a_spawned_process_pool():
    plant, controller = _core.Pendulum(mp=0.15), _afc()
    controller.step([0.05, -0.1], ts=0.01)                 # a running state to carry over
    here = _run_in_worker(plant, controller)
    with concurrent.futures.ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("spawn")) as pool:
        there = pool.submit(_run_in_worker, plant, controller).result(timeout=120)
    for a, b in zip(here, there):
        np.testing.assert_array_equal(a, b)
