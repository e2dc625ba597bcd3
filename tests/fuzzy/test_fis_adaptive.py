"""Any constant-consequent system made adaptive runs in the paper's closed loop: built from the
paper experiment's grid system, the general controller reproduces the grid controller's run."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from adaptfuzz import _core
from adaptfuzz.config import Experiment
from adaptfuzz.fuzzy import AdaptiveGeneralController, system_from_grid, table_rules
import adaptfuzz


def run(b, controller):
    return _core.simulate(plant=b.plant.plant, controller=controller, reference=b.reference, x0=b.x0, settings=b.settings,
                          disturbance=b.disturbance, sensor=b.sensor, actuator=b.actuator)


def test_general_controller_reproduces_the_grid_controller():
    exp = Experiment.load("paper").with_overrides({"simulation.t_end": 2.0, "metrics.steady_from": 1.0})
    b = exp.built
    grid_ctl = b.controller.controller
    system = system_from_grid(grid_ctl.fls, grid_ctl.theta0)
    g2, theta = system.to_grid()
    np.testing.assert_array_equal(theta, grid_ctl.theta0)
    general = AdaptiveGeneralController(system=system, p=grid_ctl.p, b_hat=grid_ctl.b_hat, gamma=grid_ctl.gamma)
    a = run(b, grid_ctl)
    c = run(b, general)
    assert a["status"] == c["status"] == "ok"
    np.testing.assert_allclose(c["u"], a["u"], rtol=0, atol=1e-9 * max(1.0, np.abs(a["u"]).max()))
    np.testing.assert_allclose(c["theta_final"], a["theta_final"], rtol=0, atol=1e-9)


def test_system_from_grid_validates_and_table_rules():
    exp = Experiment.load("paper")
    fls = exp.built.controller.controller.fls
    with pytest.raises(ValueError, match="theta: must have 25 elements"):
        system_from_grid(fls, [0.0])
    rules = table_rules("e2\\e1 NL NS Z PS PL\nPL Z PL PL PL PL\n", "u")
    assert rules[:2] == ["if e1 is NL and e2 is PL then u is Z", "if e1 is NS and e2 is PL then u is PL"]
    with pytest.raises(adaptfuzz.ParameterError, match="table: header must start with"):
        table_rules("NL NS\nZ Z Z\n", "u")


def test_exact_threshold_survives_round_trips(tmp_path):
    from adaptfuzz import io
    fls = Experiment.load("paper").built.controller.controller.fls
    system = system_from_grid(fls, np.linspace(-1, 1, 25))
    assert system.spec()["firing_threshold"] == 0.0
    X = np.random.default_rng(3).uniform([-0.5, -2], [0.5, 2], (300, 2))
    for ext in ("fll", "fis"):
        p = tmp_path / f"g.{ext}"
        io.write_system(system, p)
        back = io.read_system(p)
        assert back.spec()["firing_threshold"] == 0.0
        np.testing.assert_array_equal(back.evaluate(X), system.evaluate(X))


def test_modifications_apply_to_the_general_controller():
    fls = Experiment.load("paper").built.controller.controller.fls
    system = system_from_grid(fls, np.ones(25))
    ctl = AdaptiveGeneralController(system=system, p=[[1.0, 0.0], [0.0, 1.0]], b_hat=1.0, gamma=2.0,
                                    modification=_core.Modification.sigma(sigma=0.5))
    ctl.step([0.0, 0.0], ts=0.1)  # E1 = 0: only the leakage acts
    np.testing.assert_allclose(ctl.theta, np.ones(25) * (1 - 0.5 * 2.0 * 0.1), atol=1e-15)
    box = _core.Modification.box_projection(lower=[-0.5], upper=[0.5])
    with pytest.raises(adaptfuzz.ParameterError, match="theta0"):
        AdaptiveGeneralController(system=system, p=np.eye(2), b_hat=1.0, gamma=1.0, modification=box)


def _fis_experiment(tmp_path, keys: str, t_end: str = "2.0", steady_from: str = "1.0") -> str:
    """The paper experiment's TOML with an adaptive-general controller on its grid system written
    as tmp_path/ctl.fis; ``keys`` are extra lines of the [controller] table."""
    from importlib import resources

    from adaptfuzz import io

    grid_ctl = Experiment.load("paper").built.controller.controller
    io.write_fis(system_from_grid(grid_ctl.fls, grid_ctl.theta0), tmp_path / "ctl.fis")
    text = resources.files("adaptfuzz").joinpath("experiments/paper.toml").read_text()
    head, rest = text.split("[controller]", 1)
    tail = rest[rest.index("[controller.design]"):]
    tail = tail[: tail.index("[controller.fuzzy]")] + tail[tail.index("[simulation]"):]
    toml = head + '[controller]\ntype = "adaptive-general"\nsystem = "ctl.fis"\n' + keys + tail
    return toml.replace("t_end = 20.0", f"t_end = {t_end}").replace("steady_from = 5.0", f"steady_from = {steady_from}")


def test_experiment_file_with_a_fis_controller(tmp_path):
    from adaptfuzz import simulate
    from adaptfuzz.config import ConfigError

    base = Experiment.load("paper")
    toml = _fis_experiment(tmp_path, "gamma = 3000.0\n")
    (tmp_path / "exp.toml").write_text(toml)
    r = simulate(Experiment.load(str(tmp_path / "exp.toml")))
    ref = simulate(base.with_overrides({"simulation.t_end": 2.0, "metrics.steady_from": 1.0}))
    assert r.status == ref.status == "ok"
    np.testing.assert_allclose(r.u, ref.u, rtol=0, atol=1e-9 * max(1.0, np.abs(ref.u).max()))
    (tmp_path / "bad.toml").write_text(toml.replace('system = "ctl.fis"', 'system = "missing.fis"'))
    with pytest.raises(ConfigError, match="controller.system: cannot read"):
        Experiment.load(str(tmp_path / "bad.toml")).built
    (tmp_path / "ctl2.fis").write_text("[System]\nType='fancy'\n")
    (tmp_path / "bad2.toml").write_text(toml.replace('system = "ctl.fis"', 'system = "ctl2.fis"'))
    with pytest.raises(ConfigError, match=r"controller.system: .*ctl2.fis:2: Type: expected"):
        Experiment.load(str(tmp_path / "bad2.toml")).built


def test_the_controller_takes_the_semantics_of_its_file(tmp_path):
    from adaptfuzz import simulate
    from adaptfuzz.config import ConfigError

    runs = []
    for semantics in ("matlab", "fuzzylite"):
        toml = _fis_experiment(tmp_path, f'semantics = "{semantics}"\n', "0.5", "0.25")
        (tmp_path / f"{semantics}.toml").write_text(toml)
        runs.append(simulate(Experiment.load(str(tmp_path / f"{semantics}.toml"))))
    # a complete grid with an explicit firing threshold: both readings give the same run
    assert runs[0].status == runs[1].status == "ok"
    np.testing.assert_array_equal(runs[0].u, runs[1].u)
    (tmp_path / "bad.toml").write_text(toml.replace('semantics = "fuzzylite"', 'semantics = "octave"'))
    with pytest.raises(ConfigError, match="controller.semantics: must be 'matlab' or 'fuzzylite', got 'octave'"):
        Experiment.load(str(tmp_path / "bad.toml")).built


def test_general_controller_with_an_estimator_follows_the_grid_one(tmp_path):
    """[controller.estimator] in an adaptive-general table: the encoder-measured paper loop through
    the .fis controller matches the grid controller's paper-encoder run (rules renumbered)."""
    from adaptfuzz import simulate

    keys = 'gamma = 3000.0\n[controller.estimator]\ntype = "difference"\ntau = 0.01\n'
    toml = _fis_experiment(tmp_path, keys).replace("[simulation]", '[sensor]\nmeasured = [0]\nquantum = ["2*pi/4096", 0.0]\n\n[simulation]')
    (tmp_path / "exp.toml").write_text(toml)
    exp = Experiment.load(str(tmp_path / "exp.toml"))
    ctl = exp.built.controller.controller
    assert ctl.estimator == _core.Estimator.difference(tau=0.01)
    assert pickle.loads(pickle.dumps(ctl)) == ctl
    r = simulate(exp)
    ref = simulate(Experiment.load("paper-encoder").with_overrides({"simulation.t_end": 2.0, "metrics.steady_from": 1.0}))
    assert r.status == ref.status == "ok"
    np.testing.assert_allclose(r.u, ref.u, rtol=0, atol=1e-9 * np.abs(ref.u).max())
