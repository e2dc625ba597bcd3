"""The literature's adaptive controllers, built from experiment tables, against published
qualitative results: Rohrs' instability of the pure gradient MRAC and the sigma-modification that
removes it; MRAC's gains converging to the ideal ones under persistent excitation; L1's control
kept smooth by its filter as the adaptation gets faster; Sanner & Slotine's network on the Van der
Pol oscillator; Wang's indirect controller and the observer-based output feedback on the pendulum."""

from __future__ import annotations

import copy
import math
import pickle

import numpy as np
import pytest

import adaptfuzz
from adaptfuzz import Experiment, _core
from adaptfuzz.errors import ConfigError


def _experiment(plant: dict, controller: dict, reference: dict, x0, t_end: float, ts: float = 0.001, **extra) -> Experiment:
    return Experiment.from_dict({"name": "literature", "plant": plant, "controller": controller, "reference": reference,
                                 "initial": {"x0": list(x0)}, "simulation": {"ts": ts, "substeps": 1, "t_end": t_end},
                                 "metrics": {"steady_from": min(5.0, t_end / 2)}, **extra})


def _sine(amplitude, omega, offset=0.0):
    return {"type": "sine", "amplitude": amplitude, "omega": omega, "offset": offset}


# Rohrs et al. (1985): the reference model 3/(s + 3) driven by r = 0.3 + 1.85 sin(16.1 t) has the
# output 0.3 + 0.338 sin(16.1 t - 1.39); the loop tracks that output from the published initial
# gains K_y = -0.65, K_r = 1.14.
ROHRS_REFERENCE = _sine(1.85 * 3.0 / math.hypot(3.0, 16.1), 16.1, 0.3)


def _rohrs(sigma: float, gamma: float = 1.0):
    mrac = {"type": "mrac", "gamma": gamma, "sigma": sigma, "theta0": [-0.65, 1.14], "design": {"poles": [-3.0]}}
    return adaptfuzz.simulate(_experiment({"type": "rohrs"}, mrac, ROHRS_REFERENCE, [0.0, 0.0, 0.0], 300.0))


@pytest.mark.parametrize("gamma", [0.1, 1.0])
def test_rohrs_pure_gradient_mrac_bursts_and_sigma_modification_holds(gamma):
    pure, sigma = _rohrs(0.0, gamma), _rohrs(0.2, gamma)
    # the pure law's K_y drifts negative past the loop's margin with the unmodelled dynamics:
    # the output bursts and the run leaves its bounds; faster adaptation gets there sooner
    assert pure.status == "diverged", pure.status
    assert np.asarray(pure.theta)[-1, 0] < -100.0
    assert sigma.ok
    assert np.abs(np.asarray(sigma.theta)).max() < 2.0
    assert np.abs(np.asarray(sigma.e)[len(sigma.e) // 2:]).max() < 1.0


@pytest.mark.parametrize("gamma", [300.0, 3000.0])
def test_rohrs_the_papers_pure_law_bursts_and_its_sigma_modification_holds(gamma):
    """The paper's adaptive fuzzy controller (eq. 14, 16) on Rohrs' plant: the pure gradient law
    bursts within seconds; with the sigma-modification (sigma = 0.1) it stays bounded for 300 s."""
    ctrl = {"type": "adaptive-fuzzy", "gamma": gamma, "theta0": "random", "seed": 1, "design": {"poles": [-3.0]},
            "fuzzy": {"sets": 5, "spans": [1.0]}}

    def run(modification):
        c = {**ctrl, **({"modification": modification} if modification else {})}
        return adaptfuzz.simulate(_experiment({"type": "rohrs"}, c, ROHRS_REFERENCE, [0.0, 0.0, 0.0], 300.0))

    pure, sigma = run(None), run({"type": "sigma", "sigma": 0.1})
    assert pure.status == "diverged" and pure.diverged_at < 20.0
    assert sigma.ok and np.abs(np.asarray(sigma.theta)).max() < 1.0
    assert sigma.metrics["rms_e1_steady"] < 0.3


def test_rohrs_pure_mrac_is_stable_without_the_unmodelled_dynamics():
    mrac = {"type": "mrac", "gamma": 1.0, "theta0": [-0.65, 1.14], "design": {"poles": [-3.0]}}
    r = adaptfuzz.simulate(_experiment({"type": "rohrs", "unmodelled": False}, mrac, ROHRS_REFERENCE, [0.0], 300.0))
    assert r.ok and np.abs(np.asarray(r.e)[len(r.e) // 2:]).max() < 0.05


def test_mrac_gains_converge_to_the_ideal_ones_under_persistent_excitation():
    a, b, poles = [1.0, -0.5], 2.0, [-1.0, -2.0]
    reference = {"type": "sum", "parts": [_sine(1.0, 0.7), _sine(0.5, 2.3)]}
    exp = _experiment({"type": "companion", "a": a, "functions": ["identity", "identity"], "b": b},
                      {"type": "mrac", "gamma": 20.0, "design": {"poles": poles}}, reference, [0.0, 0.0], 300.0)
    r = adaptfuzz.simulate(exp)
    gains = np.real(np.poly(poles))[::-1][:2]  # k_1, k_2 of s^2 + k_2 s + k_1
    ideal = _core.Mrac.ideal_gains(gains, a, b)
    assert r.ok
    np.testing.assert_allclose(np.asarray(r.theta)[-1], ideal, atol=0.05)


def test_l1_filter_keeps_the_control_smooth_as_adaptation_gets_faster():
    """An open-loop unstable plant with unknown gain. As Gamma grows the loop approaches L1's
    reference system, set by the filter C(s): the tracking error and the control's total
    variation stay what the filter makes them (no high-frequency control from fast adaptation),
    and a wider filter tracks closer."""
    plant = {"type": "companion", "a": [2.0, -1.0], "functions": ["identity", "identity"], "b": 2.0}

    def run(gamma, bandwidth):
        l1 = {"type": "l1", "gamma": gamma, "bandwidth": bandwidth, "theta_bound": 10.0, "sigma_bound": 10.0, "omega_bounds": [0.5, 5.0],
              "design": {"poles": [-1.0, -1.0]}}
        r = adaptfuzz.simulate(_experiment(plant, l1, _sine(0.5, 1.0), [0.1, 0.0], 20.0))
        assert r.ok
        u = np.asarray(r.u)
        return np.abs(np.diff(u)).sum(), np.abs(np.asarray(r.e)[len(u) // 2:, 0]).max()

    runs = [run(gamma, 20.0) for gamma in (3e2, 3e3, 3e4)]
    tv, err = [r[0] for r in runs], [r[1] for r in runs]
    assert max(tv) < 2.0 * min(tv), tv
    assert max(err) < 1.3 * min(err) and max(err) < 0.05, err
    assert run(1e4, 80.0)[1] < 0.5 * err[1]


def test_rbf_network_tracks_the_van_der_pol_oscillator():
    rbf = {"type": "rbf-nn", "sets": 7, "span": [3.0, 3.0], "gamma": 50.0, "k_d": 5.0, "design": {"poles": [-2.0, -2.0]}}
    r = adaptfuzz.simulate(_experiment({"type": "van-der-pol"}, rbf, _sine(1.0, 1.0), [0.5, 0.0], 40.0))
    assert r.ok
    assert np.abs(np.asarray(r.e)[3 * len(r.e) // 4:, 0]).max() < 0.05


def _paper_with(controller: dict, **overrides) -> Experiment:
    exp = Experiment.load("paper")
    cfg = copy.deepcopy(exp.config)
    cfg["controller"] = controller
    cfg["simulation"] = {"ts": 0.005, "substeps": 1, "t_end": 20.0}
    cfg.update(overrides)
    return Experiment.from_dict(cfg, exp.source)


def test_wang_indirect_holds_the_paper_pendulum():
    wang = {"type": "wang-indirect", "sets": 5, "span": [1.0, 2.0], "gamma_f": 500.0, "gamma_g": 10.0, "g_bounds": [0.5, 3.0],
            "design": {"poles": [-5.0, -5.0], "q": [100.0, 1.0]}}
    r = adaptfuzz.simulate(_paper_with(wang))
    assert r.ok, r.status
    assert r.metrics["rms_e1_steady"] < 0.05


def test_observer_fuzzy_holds_the_paper_pendulum_from_the_angle_alone():
    obs = {"type": "observer-fuzzy", "sets": 5, "span": [0.5, 2.0], "gamma": 3000.0, "b0": 1.0, "observer_poles": [-50.0, -50.0],
           "design": {"poles": [-5.0, -5.0], "q": [100.0, 1.0]}}
    fast = adaptfuzz.simulate(_paper_with(obs))
    slow = adaptfuzz.simulate(_paper_with({**obs, "observer_poles": [-20.0, -20.0]}))
    assert fast.ok, fast.status
    # a slower observer lags more: the error it costs grows as its poles approach the loop's
    assert fast.metrics["rms_e1_steady"] < 0.05
    assert not slow.ok or slow.metrics["rms_e1_steady"] > fast.metrics["rms_e1_steady"]


def test_controllers_pickle_and_refuse_bad_tables():
    plant = {"type": "companion", "a": [1.0, -0.5], "functions": ["identity", "identity"], "b": 2.0}
    tables = [{"type": "mrac", "sigma": 0.1, "radius": 10.0}, {"type": "l1"}, {"type": "rbf-nn", "sets": 3},
              {"type": "wang-indirect", "sets": 3}, {"type": "observer-fuzzy", "sets": 3}]
    for t in tables:
        c = _experiment(plant, t, _sine(0.1, 1.0), [0.0, 0.0], 1.0).built.controller.controller
        c.step([0.01, 0.0], ts=0.001, reference=[0.0, 0.0, 0.0])
        back = pickle.loads(pickle.dumps(c))
        assert back == c and np.array_equal(back.theta, c.theta)
    bad = [({"type": "mrac", "b_sign": 2.0}, "controller.b_sign"), ({"type": "mrac", "radius": 0.0}, "controller.radius"),
           ({"type": "l1", "omega_bounds": [2.0, 1.0]}, "controller.omega_bounds"),
           ({"type": "wang-indirect", "g_bounds": [-1.0, 1.0]}, "controller.g_bounds"),
           ({"type": "observer-fuzzy", "observer_poles": [1.0, -1.0]}, "controller.observer_poles"),
           ({"type": "rbf-nn", "centres": [[0.0]], "widths": [1.0]}, "controller.centres")]
    for t, key in bad:
        with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
            _experiment(plant, t, _sine(0.1, 1.0), [0.0, 0.0], 1.0).built
    # the sampled-data-only controllers say so in the continuous mode
    exp = _experiment(plant, {"type": "l1"}, _sine(0.1, 1.0), [0.0, 0.0], 1.0)
    cfg = copy.deepcopy(exp.config)
    cfg["simulation"]["mode"] = "continuous"
    with pytest.raises(Exception, match="sampled-data mode only"):
        adaptfuzz.simulate(Experiment.from_dict(cfg))


def test_literature_plants_from_tables():
    for plant, n in [({"type": "rohrs", "unmodelled": False}, 1), ({"type": "duffing", "gamma": 0.3}, 2), ({"type": "van-der-pol", "mu": 2.0}, 2),
                     ({"type": "maglev"}, 2), ({"type": "flexible-joint", "k": 50.0}, 4)]:
        exp = _experiment(plant, {"type": "mrac"}, _sine(0.001, 1.0, 0.01 if plant["type"] == "maglev" else 0.0), [0.01] + [0.0] * (n - 1), 0.01)
        assert len(exp.built.plant.tracked) == n
    with pytest.raises(ConfigError, match=r"plant\.unmodelled"):
        _experiment({"type": "rohrs", "unmodelled": 1}, {"type": "mrac"}, _sine(0.1, 1.0), [0.0], 0.01).built
    with pytest.raises(ConfigError, match=r"plant\.mu"):
        _experiment({"type": "van-der-pol", "mu": -1.0}, {"type": "mrac"}, _sine(0.1, 1.0), [0.0, 0.0], 0.01).built
