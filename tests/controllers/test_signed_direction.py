"""The control direction's sign: b_hat may be negative (the paper assumes the sign of b known, not
positive). On a plant with b < 0, the adaptive laws with b_hat < 0 are the mirror image of those
with b > 0 and b_hat > 0: the same states and V, u and Theta-hat negated, bit for bit; so are the
baselines that take b_hat (the sliding mode, the hybrid's adaptive part)."""

import numpy as np
import pytest

import adaptfuzz
from adaptfuzz import design
from adaptfuzz._core import (AdaptiveFuzzyController, CompanionPlant, GridFls, Hybrid, Lqr, Settings, Signal, SlidingMode,
                             TriangularPartition)
from adaptfuzz.errors import ConfigError, ParameterError
from adaptfuzz.fuzzy import AdaptiveGeneralController, system_from_grid


def _run(b, b_hat, theta0, general=False):
    plant = CompanionPlant(a=[-2.0, 0.5], functions=["sin", "identity"], b=b)
    dyn = design.error_dynamics(2, poles=[-4.0, -4.0], q=[10.0, 1.0])
    fls = GridFls([TriangularPartition.uniform(5, 0.5), TriangularPartition.uniform(5, 2.0)])
    if general:
        c = AdaptiveGeneralController(system=system_from_grid(fls, theta0), p=dyn.p, b_hat=b_hat, gamma=1000.0)
    else:
        c = AdaptiveFuzzyController(fls=fls, p=dyn.p, b_hat=b_hat, gamma=1000.0, theta0=theta0)
    s = Settings(ts=1e-3, t_end=8.0, tracked=[0, 1])
    return adaptfuzz.simulate(plant=plant, controller=c, reference=Signal.sine(amplitude=0.3), settings=s, x0=[0.2, 0.0],
                              steady_from=4.0)


def test_negative_b_hat_is_accepted_and_kept():
    fls = GridFls([TriangularPartition.uniform(3, 1.0)] * 2)
    c = AdaptiveFuzzyController(fls=fls, p=np.eye(2), b_hat=-2.0, gamma=1.0, theta0=np.zeros(9))
    assert c.b_hat == -2.0
    c.step([0.0, 0.5], ts=1e-3)
    assert c.e1 == pytest.approx(-2.0 * 0.5, abs=1e-15)   # E1 = B^T P E with B = [0, b_hat]^T


def test_both_signs_mirror_each_other_exactly():
    rng = np.random.default_rng(3)
    theta0 = rng.uniform(-0.1, 0.1, 25)
    pos = _run(1.5, 1.0, theta0)
    neg = _run(-1.5, -1.0, -theta0)
    assert pos.ok and neg.ok and pos.metrics["rms_e1_steady"] < 2e-2
    np.testing.assert_array_equal(neg.x, pos.x)
    np.testing.assert_array_equal(neg.u, -pos.u)
    np.testing.assert_array_equal(neg.theta, -pos.theta)
    np.testing.assert_array_equal(neg.E1, -pos.E1)
    np.testing.assert_array_equal(neg.V, pos.V)


def test_the_wrong_sign_does_not_track():
    theta0 = np.zeros(25)
    right = _run(-1.5, -1.0, theta0)
    wrong = _run(-1.5, 1.0, theta0)
    assert right.ok and right.metrics["rms_e1_steady"] < 2e-2
    assert (not wrong.ok) or wrong.metrics["rms_e1_steady"] > 10 * right.metrics["rms_e1_steady"]


def test_design_accepts_a_negative_b_hat_and_keeps_p():
    pos = design.error_dynamics(2, poles=[-5, -5], q=[100, 1], b_hat=2.0)
    neg = design.error_dynamics(2, poles=[-5, -5], q=[100, 1], b_hat=-2.0)
    np.testing.assert_array_equal(neg.p, pos.p)
    np.testing.assert_array_equal(neg.e1_weights, -pos.e1_weights)
    with pytest.raises(design.DesignError, match="b_hat: must be finite and nonzero"):
        design.error_dynamics(2, poles=[-5, -5], b_hat=0.0)


def test_toml_and_general_controller_take_a_negative_b_hat():
    exp = adaptfuzz.Experiment.load("paper").with_overrides({"controller.b_hat": -1.0})
    assert exp.built.controller.controller.b_hat == -1.0
    theta0 = np.linspace(-0.05, 0.05, 25)
    pos = _run(1.5, 1.0, theta0, general=True)
    neg = _run(-1.5, -1.0, -theta0, general=True)
    np.testing.assert_array_equal(neg.x, pos.x)
    np.testing.assert_array_equal(neg.theta, -pos.theta)


# ------------------------------------------------------------------ the baselines that take b_hat

def _run_baseline(b, controller):
    plant = CompanionPlant(a=[-2.0, 0.5], functions=["sin", "identity"], b=b)
    s = Settings(ts=1e-3, t_end=8.0, tracked=[0, 1])
    return adaptfuzz.simulate(plant=plant, controller=controller, reference=Signal.sine(amplitude=0.3), settings=s,
                              x0=[0.2, 0.0], steady_from=4.0)


def _sliding(b_hat):
    return SlidingMode(lambda_=[4.0], k=5.0, phi=0.05, b_hat=b_hat)


def _hybrid(b_hat, theta0, kp, kd):
    dyn = design.error_dynamics(2, poles=[-4.0, -4.0], q=[10.0, 1.0])
    fls = GridFls([TriangularPartition.uniform(5, 0.5), TriangularPartition.uniform(5, 2.0)])
    fuzzy = AdaptiveFuzzyController(fls=fls, p=dyn.p, b_hat=b_hat, gamma=1000.0, theta0=theta0)
    return Hybrid(adaptive=fuzzy, linear=Lqr(gains=[kp, kd]))


@pytest.mark.parametrize("kind", ["sliding-mode", "hybrid"])
def test_baselines_mirror_each_other_exactly_on_a_plant_with_b_negative(kind):
    # u negated exactly on the plant with b negated: the same states, V and surface s (E1 of the sliding mode)
    theta0 = np.random.default_rng(5).uniform(-0.1, 0.1, 25)
    if kind == "sliding-mode":
        pos, neg = _run_baseline(1.5, _sliding(1.0)), _run_baseline(-1.5, _sliding(-1.0))
        np.testing.assert_array_equal(neg.E1, pos.E1)
    else:
        pos, neg = _run_baseline(1.5, _hybrid(1.0, theta0, 4.0, 2.0)), _run_baseline(-1.5, _hybrid(-1.0, -theta0, -4.0, -2.0))
        np.testing.assert_array_equal(neg.theta, -pos.theta)
        np.testing.assert_array_equal(neg.E1, -pos.E1)
    assert pos.ok and neg.ok and neg.metrics["rms_e1_steady"] < 2e-2
    np.testing.assert_array_equal(neg.x, pos.x)
    np.testing.assert_array_equal(neg.u, -pos.u)
    np.testing.assert_array_equal(neg.V, pos.V)


def test_sliding_mode_with_the_wrong_sign_does_not_track():
    right, wrong = _run_baseline(-1.5, _sliding(-1.0)), _run_baseline(-1.5, _sliding(1.0))
    assert right.ok and right.metrics["rms_e1_steady"] < 2e-2
    assert (not wrong.ok) or wrong.metrics["rms_e1_steady"] > 10 * right.metrics["rms_e1_steady"]


def test_sliding_mode_b_hat_zero_is_a_parameter_error():
    for bad, msg in [(0.0, r"^b_hat: must be nonzero$"), (-0.0, r"^b_hat: must be nonzero$"),
                     (float("inf"), r"^b_hat: must be finite, got inf$")]:
        with pytest.raises(ParameterError, match=msg) as info:
            _sliding(bad)
        assert info.value.field == "b_hat"


COMPANION_B_NEGATIVE = {
    "name": "companion-b-negative",
    "plant": {"type": "companion", "a": [-2.0, 0.5], "functions": ["sin", "identity"], "b": -1.5},
    "reference": {"type": "sine", "amplitude": 0.3},
    "initial": {"x0": [0.2, 0.0]},
    "controller": {"type": "sliding-mode", "lambda": 4.0, "k": 5.0, "phi": 0.05},
    "simulation": {"ts": 1e-3, "t_end": 8.0},
    "metrics": {"steady_from": 4.0},
}


def test_toml_sliding_mode_takes_b_hat_of_either_sign_and_refuses_zero():
    # without b_hat, the model's linearisation gives it: negative here, as b
    exp = adaptfuzz.Experiment.from_dict(COMPANION_B_NEGATIVE)
    assert exp.built.controller.meta["b_hat"] == pytest.approx(-1.5, rel=1e-9)
    r = adaptfuzz.simulate(exp)
    assert r.ok and r.metrics["rms_e1_steady"] < 2e-2
    given = adaptfuzz.simulate(exp.with_overrides({"controller.b_hat": -1.0}))
    assert given.ok and given.metrics["rms_e1_steady"] < 2e-2
    with pytest.raises(ConfigError, match=r"controller.b_hat: must be nonzero$"):
        exp.with_overrides({"controller.b_hat": 0.0})


def test_toml_sliding_mode_without_b_hat_on_a_model_whose_input_gain_is_zero():
    # the DC motor tracked on angle and speed: the voltage acts on the current, not on the speed
    cfg = {"name": "dc-motor", "plant": {"type": "dc-motor"}, "reference": {"type": "sine", "amplitude": 1.0},
           "controller": {"type": "sliding-mode"}, "simulation": {"ts": 1e-3, "t_end": 1.0}}
    with pytest.raises(ConfigError, match=r"dc-motor: controller.b_hat: missing, and the model's linearised input gain on the "
                                          r"last tracked state is 0 \(the input does not act on it directly\): give b_hat$"):
        adaptfuzz.Experiment.from_dict(cfg, source="dc-motor")
