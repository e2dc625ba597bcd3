"""simulate() from an experiment file or from the core objects themselves gives the same Result."""

import math

import numpy as np
import pytest

import adaptfuzz
from adaptfuzz import ConfigError, design
from adaptfuzz.controllers import AdaptiveFuzzyController, GridFls, TriangularPartition
from adaptfuzz.plants import Pendulum, StribeckFriction
from adaptfuzz.signals import Actuator, Sensor, Settings, Signal


def paper_by_hand():
    """The packaged paper experiment (paper.toml) written out with the core classes."""
    dyn = design.error_dynamics(2, poles=[-5.0, -5.0], q=[100.0, 1.0])
    fls = GridFls(partitions=[TriangularPartition.uniform(5, 0.5), TriangularPartition.uniform(5, 2.0)], tnorm="product")
    theta0 = np.random.default_rng(1).uniform(-0.01, 0.01, fls.n_rules)
    return dict(
        plant=Pendulum(mc=1.0, mp=0.1, l=0.5, g=9.8, friction=StribeckFriction(fc=0.01, fv=0.005, fs=0.005, vs=0.1)),
        controller=AdaptiveFuzzyController(fls=fls, p=dyn.p, b_hat=1.0, gamma=3000.0, theta0=theta0),
        reference=Signal.sine(amplitude=math.pi / 6, omega=1.0),
        disturbance=Signal.sum([Signal.sine(amplitude=0.5, omega=2.0), Signal.step(time=10.0, after=0.5)]),
        settings=Settings(ts=1e-3, t_end=20.0, tracked=[0, 1], substeps=1, bounds=[(0, math.pi / 2)], mode="sampled"),
        x0=[math.pi / 12, 0.0], sensor=Sensor(), actuator=Actuator())


def test_core_objects_give_the_paper_experiment_bit_for_bit():
    file = adaptfuzz.simulate(adaptfuzz.Experiment.load("paper"))
    hand = adaptfuzz.simulate(**paper_by_hand())
    for name in ("t", "x", "x_ref", "e", "u", "u_cmd", "theta", "theta_t", "E1", "V", "theta_final"):
        np.testing.assert_array_equal(getattr(hand, name), getattr(file, name), err_msg=name)
    assert hand.status == file.status == "ok"
    assert hand.metrics == file.metrics


def test_core_objects_defaults_and_errors():
    objs = paper_by_hand()
    for k in ("disturbance", "sensor", "actuator", "x0"):
        objs.pop(k)
    r = adaptfuzz.simulate(**objs, steady_from=2.0)
    assert r.ok and r.experiment is None and r.x[0].tolist() == [0.0, 0.0]
    with pytest.raises(ConfigError, match="simulate with core objects needs controller"):
        adaptfuzz.simulate(plant=objs["plant"], reference=objs["reference"], settings=objs["settings"])
    with pytest.raises(ConfigError, match=r"overrides \(controller__gamma\) apply to an experiment"):
        adaptfuzz.simulate(**objs, controller__gamma=1.0)
    with pytest.raises(ConfigError, match="give an experiment"):
        adaptfuzz.simulate()
    with pytest.raises(ConfigError, match="an experiment is an Experiment, a packaged name or a TOML path, got int"):
        adaptfuzz.simulate(3)


def test_thinned_theta_log_is_every_mth_row_of_the_full_one_and_leaves_the_run_unchanged():
    full = adaptfuzz.simulate("paper")
    thin = adaptfuzz.simulate("paper", simulation__theta_every=100)
    # Theta-hat on rows 0, 100, 200, ... (t = 0, 0.1 s, ...); every other log and the metrics as before
    np.testing.assert_array_equal(thin.theta_t, full.t[::100])
    np.testing.assert_array_equal(thin.theta, full.theta[::100])
    np.testing.assert_array_equal(thin.x, full.x)
    np.testing.assert_array_equal(thin.u, full.u)
    assert thin.theta.shape == (len(full.t[::100]), 25)
    assert thin.metrics["rms_e1_steady"] == full.metrics["rms_e1_steady"]
    with pytest.raises(ValueError, match="theta_every: must be >= 1, got 0"):
        Settings(ts=1e-3, t_end=1.0, tracked=[0, 1], theta_every=0)
