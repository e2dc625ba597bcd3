"""Theorem 1 (Section 2) checked numerically on matched companion-form plants (docs/theory.md).

The packaged experiments theorem1 (order 2: sin, x|x|) and theorem1-order3 (sin, tanh, identity)
choose the plants; the tests vary them through overrides.
"""

import numpy as np
import pytest

import adaptfuzz
from adaptfuzz import ConfigError, _core, design
from adaptfuzz.analysis import excitation

#: numpy >= 2 names it trapezoid; 1.24 to 1.26 (which the project supports) only trapz
trapezoid = getattr(np, "trapezoid", None) or np.trapz

CASES = {"theorem1": 60.0, "theorem1-order3": 80.0}  # experiment -> end of the transient (s)


def run(name, **overrides):
    return adaptfuzz.simulate(adaptfuzz.Experiment.load(name), **overrides)


def max_e_after(r, t0):
    return float(np.max(np.abs(r.e[r.t >= t0])))


@pytest.mark.parametrize("name", sorted(CASES))
def test_continuous_mode_tracks_and_v_never_rises(name):
    r = run(name)
    steady = CASES[name]
    assert r.ok, r.reason
    assert r.experiment.built.settings.mode == "continuous"
    e = max_e_after(r, steady)
    rise = float(np.max(np.diff(r.V)))
    print(f"{name}: max|e| after {steady:g} s = {e:.2e}; largest rise of V between samples {rise:.2e} (V(0) = {r.V[0]:.4f})")
    assert e < 1e-4
    assert rise <= 1e-9 * r.V[0]
    assert r.V[-1] < 1e-6 * r.V[0]
    # bounded: V(t) <= V(0) confines Theta-hat to ||Theta-hat - Theta|| <= sqrt(gamma V(0) b_hat / |b|)
    c = r.experiment.built.controller.controller
    b = r.experiment.built.plant.plant.b
    radius = np.sqrt(np.max(c.gamma) * r.V[0] * abs(c.b_hat) / abs(b))
    dist = np.linalg.norm(r.theta - r.theta_true, axis=1)
    assert np.max(dist) <= radius * (1 + 1e-9)
    # the Result carries the true parameters beside theta
    np.testing.assert_allclose(r.theta_true, r.experiment.built.plant.plant.true_parameters, rtol=0, atol=0)
    assert r.theta.shape[1] == r.theta_true.size == r.e.shape[1] + 1


@pytest.mark.parametrize("name", sorted(CASES))
def test_sampled_data_mode_converges_and_reports_v_rise(name):
    r = run(name, simulation__mode="sampled")
    steady = CASES[name]
    assert r.ok, r.reason
    e = max_e_after(r, steady)
    rise = float(np.max(np.diff(r.V)))
    print(f"{name}, sampled-data (Ts = 1 ms): max|e| after {steady:g} s = {e:.2e}; largest rise of V {rise:.2e} = {rise / r.V[0]:.2e} of V(0)")
    assert e < 1e-3
    assert r.V[-1] < 1e-4 * r.V[0]


def test_persistent_excitation_decides_parameter_convergence():
    rich = run("theorem1")
    rel = np.abs(rich.theta_final - rich.theta_true) / np.abs(rich.theta_true)
    const = run("theorem1", reference={"type": "constant", "value": 1.0})
    rel_c = np.abs(const.theta_final - const.theta_true) / np.abs(const.theta_true)
    t0, lo, hi = excitation(rich.t, rich.regressor, 10.0, every=500)
    t0c, loc, hic = excitation(const.t, const.regressor, 10.0, every=500)
    late = t0c >= 40.0
    print(f"rich reference: parameter errors {np.round(rel, 6)}, alpha0 = min lambda_min = {lo.min():.3f}, alpha1 = {hi.max():.3f}")
    print(f"constant reference: max|e| after 60 s = {max_e_after(const, 60.0):.1e}, parameter errors {np.round(rel_c, 3)}, "
          f"lambda_min after 40 s <= {loc[late].max():.1e}")
    assert np.all(rel < 0.01)
    assert lo.min() > 0.1                     # alpha0 > 0: persistently exciting
    assert max_e_after(const, 60.0) < 1e-4    # the error still converges ...
    assert np.max(rel_c) > 0.1                # ... the parameters do not
    assert loc[late].max() < 1e-6 * hic[late].max()   # no excitation: the Gram matrix is singular


@pytest.mark.parametrize("factor", [0.5, 1.0, 2.0, 5.0])
def test_unknown_b_only_its_sign_known(factor):
    r = run("theorem1", plant__b=2.0 * factor, simulation__t_end=150.0, metrics__steady_from=120.0)
    assert r.experiment.built.controller.controller.b_hat == 2.0
    assert r.ok
    e = max_e_after(r, 120.0)
    print(f"b = {factor} x nominal (b_hat = nominal): max|e| after 120 s = {e:.1e}")
    assert e < 1e-3
    assert np.max(np.diff(r.V)) <= 1e-9 * r.V[0]


def test_negative_b_with_its_sign():
    r = run("theorem1", plant__b=-2.0, controller__b_hat=-2.0)
    assert r.ok
    assert max_e_after(r, 60.0) < 1e-4
    np.testing.assert_allclose(r.theta_final, r.theta_true, rtol=0.01)
    with pytest.raises(ConfigError, match=r"controller.b_hat: must have the sign of b, but b-hat = 2 and b = -2"):
        adaptfuzz.Experiment.load("theorem1").with_overrides({"plant.b": -2.0})


def test_lqr_design_for_order3_and_p_from_q():
    exp = adaptfuzz.Experiment.load("theorem1-order3").with_overrides(
        {"controller.design": {"method": "lqr", "lqr_q": [4.0, 1.0, 0.1], "lqr_r": 1.0, "q": [1.0, 1.0, 1.0]}})
    meta = exp.built.controller.meta
    a, p, q = meta["A"], meta["P"], meta["Q"]
    np.testing.assert_allclose(a.T @ p + p @ a, -q, atol=1e-10)
    assert np.all(np.linalg.eigvals(a).real < 0)
    r = adaptfuzz.simulate(exp)
    assert r.ok and np.max(np.diff(r.V)) <= 1e-9 * r.V[0]


def test_any_order_design():
    for n in (1, 2, 3, 4, 5):
        dyn = design.error_dynamics(n, poles=[-1.0 - 0.5 * i for i in range(n)])
        np.testing.assert_allclose(dyn.a.T @ dyn.p + dyn.p @ dyn.a, -np.eye(n), atol=1e-9)
        k = design.lqr_gains(np.ones(n))
        assert np.all(np.linalg.eigvals(design.companion_matrix(k)).real < 0)


@pytest.mark.parametrize("override, message", [
    ({"controller.gamma": 0.0}, r"theorem1.toml: controller.gamma: must be > 0, got 0 \(parameter 0\)"),
    ({"controller.gamma": [1.0, -1.0, 1.0]}, r"controller.gamma: must be > 0, got -1 \(parameter 1\)"),
    ({"controller.modification": {"type": "projection", "radius": 0.0}}, r"controller.modification.radius: must be > 0, got 0"),
    ({"controller.modification": {"type": "projection", "radius": -2.0}}, r"controller.modification.radius: must be > 0, got -2"),
    ({"controller.modification": {"type": "sigma", "sigma": -0.1}}, r"controller.modification.sigma: must be >= 0, got -0.1"),
    ({"controller.modification": {"type": "e-modification", "nu": -1.0}}, r"controller.modification.nu: must be >= 0, got -1"),
    ({"controller.modification": {"type": "switching-sigma", "sigma": 0.1, "threshold": 0.0}}, r"controller.modification.threshold: must be > 0, got 0"),
    ({"controller.modification": {"type": "dead-zone", "width": -1.0}}, r"controller.modification.width: must be >= 0, got -1"),
    ({"controller.modification": {"type": "dead-zone", "width": 0.1, "tau_f": -1.0}}, r"controller.modification.tau_f: must be >= 0, got -1"),
    ({"controller.modification": {"type": "box", "lower": 1.0, "upper": -1.0}}, r"controller.modification.upper: must be > lower"),
    ({"controller.modification": {"type": "leakage"}}, r"controller.modification.type: unknown type 'leakage'"),
    ({"controller.modification": {"type": "sigma", "sgima": 1.0}}, r"controller.modification.sgima: unknown key; did you mean 'sigma'\?"),
    ({"controller.b_hat": 0.0}, r"controller.b_hat: must be nonzero"),
    ({"plant.b": 0.0}, r"plant.b: must be nonzero"),
    ({"plant.functions": ["sin", "sinh"]}, r"plant.functions\[1\]: unknown function \"sinh\""),
    ({"plant.a": [1.0]}, r"plant.functions: must have 1 elements \(one per coefficient of a\), got 2"),
    ({"controller.theta0": [0.0, 0.0]}, r"controller.theta0: expected 3 values, got 2"),
    ({"controller.design": {"poles": [1.0, -2.0]}}, r"controller.design.poles: must all have negative real parts"),
])
def test_bad_settings_name_the_key(override, message):
    with pytest.raises(ConfigError, match=message):
        adaptfuzz.Experiment.load("theorem1").with_overrides(override)


def test_core_rejects_p_that_does_not_solve_eq8():
    with pytest.raises(adaptfuzz.ParameterError, match=r"p: does not solve eq. \(8\)"):
        _core.RegressorAdaptiveController(functions=["sin", "identity"], gains=[2.0, 3.0], p=np.eye(2), b_hat=1.0, gamma=1.0, theta0=np.zeros(3))


def test_excitation_measure_matches_a_direct_integral():
    t = np.linspace(0.0, 10.0, 10001)
    psi = np.stack([np.sin(t), np.cos(2 * t)], axis=1)
    t0, lo, hi = excitation(t, psi, 2.0, every=2500)
    for s, a, b in zip(t0, lo, hi):
        m = (t >= s) & (t <= s + 2.0 + 1e-9)
        g = trapezoid(psi[m, :, None] * psi[m, None, :], t[m], axis=0)
        np.testing.assert_allclose([a, b], np.linalg.eigvalsh(g)[[0, -1]], rtol=1e-9)
    with pytest.raises(ValueError, match="window: 20 s is longer than the run"):
        excitation(t, psi, 20.0)


def test_cli_run_theorem1_writes_the_figures(tmp_path):
    from adaptfuzz.cli import main

    assert main(["run", "theorem1", "--out", str(tmp_path)]) == 0
    for f in ("lyapunov.png", "estimates.png", "excitation.png", "fig6.png", "metrics.json"):
        assert (tmp_path / f).stat().st_size > 0, f


def test_adaptive_fls_of_order3_on_the_grid():
    """Inputs e1..e3, 5 sets each: 125 rules, 8 firing per step (Theorem 3 on a 3rd-order plant)."""
    exp = adaptfuzz.Experiment.load("theorem1-order3").with_overrides({
        "controller": {"type": "adaptive-fuzzy", "gamma": 1000.0, "b_hat": 1.0, "theta0": "zeros",
                       "design": {"poles": [-2.0, -2.0, -2.0], "q": [1.0, 1.0, 1.0]},
                       "fuzzy": {"sets": 5, "spans": [0.5, 1.0, 2.0]}},
        "reference": {"type": "sine", "amplitude": 0.3, "omega": 1.0},
        "simulation.mode": "sampled", "simulation.t_end": 40.0, "metrics.steady_from": 20.0})
    assert exp.built.controller.meta["fls"].n_rules == 125
    r = adaptfuzz.simulate(exp)
    low = adaptfuzz.simulate(exp.with_overrides({"controller.gamma": 10.0}))
    print(f"adaptive FLS, order 3, 125 rules: steady RMS |e1| = {r.metrics['rms_e1_steady']:.2e} at gamma = 1000, "
          f"{low.metrics['rms_e1_steady']:.2e} at gamma = 10")
    assert r.ok and r.theta.shape[1] == 125
    assert r.metrics["rms_e1_steady"] < 5e-3
    assert r.metrics["rms_e1_steady"] < 0.1 * low.metrics["rms_e1_steady"]
    assert r.theta_true is None and r.regressor.shape == (0, 0)
    # V is the E part, 1/2 E^T P E, for the adaptive FLS
    p = exp.built.controller.meta["P"]
    e = r.e[-1]
    assert r.V[-1] == pytest.approx(0.5 * e @ p @ e, rel=1e-9, abs=1e-15)
