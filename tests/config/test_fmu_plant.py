"""FMU plants: the paper's pendulum as a model-exchange or co-simulation FMU (built here, tests/pendulum_fmu.py)
runs through the core loop and gives the native pendulum's run; simulate, compare and Monte Carlo take it; errors
name the key."""

import copy
import os
import pickle
import re
import shutil
import sys
import textwrap

import numpy as np
import pytest

import adaptfuzz
from adaptfuzz import _core
from adaptfuzz.config import ConfigError, Experiment
from adaptfuzz.studies import montecarlo
from adaptfuzz.studies.compare import compare

fmpy = pytest.importorskip("fmpy", reason="fmpy is not installed (pip install 'adaptfuzz[fmu]')")
CC = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
pytestmark = pytest.mark.skipif(CC is None, reason="no C compiler found (set CC or install cc/gcc/clang)")

from pendulum_fmu import PAPER, build_pendulum_fmu  # noqa: E402

# The FMU's x' is the native pendulum's, written in the same order of operations, and the loop integrates
# both with the same RK4: the measured largest |x_fmu - x_native| and |u_fmu - u_native| over the paper's
# 20 s are 0 (bit for bit). The tests allow 1e-12, the integrator's rounding over a run.
ATOL = 1e-12
SHORT = {"simulation.t_end": 5.0, "metrics.steady_from": 2.0}


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    d = tmp_path_factory.mktemp("plant-fmu")
    return {"both": build_pendulum_fmu(d / "both"),
            "me": build_pendulum_fmu(d / "me", interfaces=("model-exchange",)),
            "cs": build_pendulum_fmu(d / "cs", interfaces=("co-simulation",)),
            "events": build_pendulum_fmu(d / "events", interfaces=("model-exchange",), event_indicators=1),
            "heavy": build_pendulum_fmu(d / "heavy", params={"mp": 0.3})}


def plant_table(fmu, **extra):
    return {"type": "fmu", "path": str(fmu), "states": ["phi", "omega"], "input": "F", "disturbance": "d",
            "bounds": [[0, "pi/2"]], "parameters": {"mp": 0.1}, **extra}


def with_fmu(base: Experiment, fmu, **extra) -> Experiment:
    cfg = copy.deepcopy(base.config)
    cfg["plant"] = plant_table(fmu, **extra)
    return Experiment.from_dict(cfg, base.source)


@pytest.fixture(scope="module")
def paper():
    return Experiment.load("paper")


def test_the_paper_run_through_the_fmu_is_the_native_run(paper, fmus):
    native = adaptfuzz.simulate(paper)
    exp = with_fmu(paper, fmus["both"])
    assert isinstance(exp.built.plant.plant, _core.PythonPlant) and exp.built.plant.kind == "fmu"
    run = adaptfuzz.simulate(exp)
    assert run.status == native.status == "ok"
    assert run.x.shape == native.x.shape
    np.testing.assert_allclose(run.x, native.x, rtol=0, atol=ATOL)
    np.testing.assert_allclose(run.u, native.u, rtol=0, atol=ATOL)
    np.testing.assert_allclose(run.theta, native.theta, rtol=0, atol=ATOL)
    for k in ("rms_e1_steady", "max_abs_u", "iae"):
        assert run.metrics[k] == pytest.approx(native.metrics[k], rel=1e-9)


def test_plant_facts_come_from_the_table_and_the_fmu(paper, fmus):
    pb = with_fmu(paper, fmus["me"], angles=[0]).built.plant
    assert pb.tracked == [0, 1] and pb.bounds == [(0, pytest.approx(np.pi / 2))] and pb.angles == [0] and pb.wrap == [0]
    assert pb.state_names == ["pole angle from upright", "angular velocity"]  # the FMU's descriptions
    assert pb.state_units == ["rad", "rad/s"] and pb.roles == ["position", "velocity"]
    assert (pb.input_name, pb.input_unit) == ("force on the cart", "N")
    pb = with_fmu(paper, fmus["me"], state_names=["a", "w"], state_units=["deg", "deg/s"], roles=["", "velocity"],
                  input_name="force", input_unit="kN").built.plant
    assert (pb.state_names, pb.state_units, pb.roles, pb.input_name, pb.input_unit) == \
        (["a", "w"], ["deg", "deg/s"], ["", "velocity"], "force", "kN")


def test_states_may_be_declared_in_another_order(paper, fmus):
    """x = [omega, phi] in the loop: the FMU's states are permuted, not misread."""
    exp = with_fmu(paper, fmus["me"], states=["omega", "phi"])
    x, u, d = np.array([0.7, 0.3]), 2.0, 0.25
    native = paper.built.plant.plant.derivative([0.3, 0.7], u, 0.0, d)
    np.testing.assert_array_equal(exp.built.plant.plant.derivative(x, u, 0.0, d), native[::-1])


def test_parameters_are_set_before_initialisation(paper, fmus):
    """plant.parameters.mp = 0.3 through the FMU is the native pendulum with mp = 0.3; so is an FMU whose start value is 0.3."""
    heavy = paper.with_overrides({**SHORT, "plant.mp": 0.3})
    native = adaptfuzz.simulate(heavy)
    for path, mp in ((fmus["both"], 0.3), (fmus["heavy"], 0.3)):
        exp = with_fmu(heavy, path, parameters={"mp": mp})
        np.testing.assert_allclose(adaptfuzz.simulate(exp).x, native.x, rtol=0, atol=ATOL)
    light = with_fmu(heavy, fmus["both"], parameters={"mp": 0.1})
    assert np.max(np.abs(adaptfuzz.simulate(light).x - native.x)) > 1e-4


def test_compare_nominal_through_the_fmu(paper, fmus):
    short = paper.with_overrides(SHORT)
    rows_native, _ = compare(short, ["adaptive-fuzzy", "pid"], ["nominal"])
    rows_fmu, results = compare(with_fmu(short, fmus["both"]), ["adaptive-fuzzy", "pid"], ["nominal"])
    assert [(r["scenario"], r["controller"], r["status"]) for r in rows_fmu] == \
        [(r["scenario"], r["controller"], r["status"]) for r in rows_native] == [("nominal", "adaptive-fuzzy", "ok"), ("nominal", "pid", "ok")]
    for a, b in zip(rows_fmu, rows_native):
        for k in ("rms_e1_steady", "max_abs_u", "iae", "tv_u"):
            assert a[k] == pytest.approx(b[k], rel=1e-9, abs=1e-15), (a["controller"], k)


@pytest.mark.parametrize("scenario, what", [("mass+50%", "the pole mass mp"), ("friction-x3", "the friction levels fc, fv, fs")])
def test_compare_refuses_the_scenarios_that_edit_native_tables(paper, fmus, scenario, what):
    """The FMU's parameters are its own: mass+50% and friction-x3 name the scenario and the plant, not a nominal run."""
    exp = with_fmu(paper.with_overrides(SHORT), fmus["both"])
    with pytest.raises(ConfigError, match=rf"--scenarios: scenario '{re.escape(scenario)}' scales {what}.*which the 'fmu' "
                                          rf"\(.*both/pendulum.fmu\) plant of 'paper' does not have: leave the scenario out; vary the "
                                          rf"FMU's parameters by name in a study \(plant.parameters.NAME\)$"):
        compare(exp, ["adaptive-fuzzy"], [scenario])


def test_monte_carlo_through_the_fmu(paper, fmus, tmp_path):
    """10 runs drawing the FMU's pole mass, the disturbance amplitude and Theta-hat(0): each row is the native run of its draw."""
    base = with_fmu(paper.with_overrides(SHORT), fmus["both"])
    study = {"runs": 10, "seed": 3, "vary_theta0_seed": True,
             "vary": {"plant.parameters.mp": {"uniform": [0.05, 0.3]}, "disturbance.parts[0].amplitude": {"uniform": [0.0, 2.0]}}}
    mc = montecarlo.load(base, study=study)
    assert montecarlo.run(mc, tmp_path / "mc.sqlite", chunk=5) == {"done": 0, "ran": 10, "todo": 0}
    _, rows = montecarlo.read_rows(tmp_path / "mc.sqlite")
    assert [r["run"] for r in rows] == list(range(10)) and all(r["status"] == "ok" for r in rows)
    assert len({r["params"]["plant.parameters.mp"] for r in rows}) == 10
    for r in rows:
        p = r["params"]
        native = adaptfuzz.simulate(paper.with_overrides({**SHORT, "plant.mp": p["plant.parameters.mp"],
                                                          "disturbance.parts[0].amplitude": p["disturbance.parts[0].amplitude"],
                                                          "controller.seed": p["controller.seed"]}))
        for k in ("rms_e1_steady", "max_abs_u", "iae"):
            assert r[k] == pytest.approx(native.metrics[k], rel=1e-9), (r["run"], k)


def test_a_relative_path_is_read_from_the_experiment_files_folder(fmus, tmp_path):
    shutil.copy(fmus["me"], tmp_path / "pendulum.fmu")
    (tmp_path / "fmu.toml").write_text(textwrap.dedent("""\
        name = "fmu-pendulum"
        [plant]
        type = "fmu"
        path = "pendulum.fmu"
        states = ["phi", "omega"]
        input = "F"
        [reference]
        type = "sine"
        amplitude = "pi/6"
        [initial]
        x0 = ["pi/12", 0.0]
        [controller]
        type = "adaptive-fuzzy"
        gamma = 3000.0
        [controller.design]
        poles = [-5.0, -5.0]
        q = [100.0, 1.0]
        [controller.fuzzy]
        sets = 5
        spans = [0.5, 2.0]
        [simulation]
        t_end = 2.0
        [metrics]
        steady_from = 1.0
        """))
    cwd = os.getcwd()
    try:
        os.chdir(tmp_path.parent)
        r = adaptfuzz.simulate(Experiment.load(tmp_path / "fmu.toml"))
    finally:
        os.chdir(cwd)
    assert r.status == "ok" and r.metrics["max_abs_e1_steady"] < 0.05


def test_the_plant_pickles_and_runs_where_it_is_unpickled(paper, fmus):
    plant = with_fmu(paper, fmus["me"]).built.plant.plant
    again = pickle.loads(pickle.dumps(plant))
    x = [0.2, -0.4]
    np.testing.assert_array_equal(again.derivative(x, 1.5, 0.0, 0.1), plant.derivative(x, 1.5, 0.0, 0.1))
    np.testing.assert_array_equal(again.derivative(x, 1.5, 0.0, 0.1), paper.built.plant.plant.derivative(x, 1.5, 0.0, 0.1))


def test_runs_in_parallel_threads_give_the_serial_results(paper, fmus):
    """simulate_many runs in rayon threads: every run owns its FMU instance, and each call is whole."""
    exps = [with_fmu(paper.with_overrides({**SHORT, "controller.seed": s}), fmus["both"]) for s in range(4)]
    exps.append(exps[0])  # one experiment twice in a batch: one instance shared by two threads
    batch = adaptfuzz.simulate_many(exps)
    for e, r in zip(exps, batch):
        np.testing.assert_array_equal(r.x, adaptfuzz.simulate(e).x)


# ------------------------------------------------------------------ what is refused, with the key

@pytest.mark.parametrize("extra, key, message", [
    ({"interface": "simulation"}, "plant.interface", r"must be one of model-exchange, co-simulation, got 'simulation'$"),
    ({"states": ["phi"]}, "plant.states", r"must list each of the FMU's 2 continuous states once.*missing: omega"),
    ({"states": ["phi", "theta"]}, "plant.states", r"not states of the FMU: theta; missing: omega"),
    ({"states": ["phi", "phi"]}, "plant.states", r"missing: omega; a state is listed twice"),
    ({"input": "u"}, "plant.input", r"the FMU has no variable 'u'; its inputs: F, d$"),
    ({"input": "mp"}, "plant.input", r"'mp' is a parameter Real, not a Real input$"),
    ({"disturbance": "F"}, "plant.disturbance", r"'F' is already the input u$"),
    ({"parameters": {"mass": 1.0}}, "plant.parameters.mass", r"not a parameter of the FMU; its parameters: fc, fs, fv, g, l, mc, mp, substeps, vs$"),
    ({"parameters": {"substeps": 1.5}}, "plant.parameters.substeps", r"an Integer parameter, got 1.5$"),
    ({"tracked": [0, 2]}, "plant.tracked", r"must be a list of state indices below 2, got \[0, 2\]$"),
    ({"bounds": [[0, -1.0]]}, "plant.bounds[0]", r"bound must be > 0, got -1$"),
    ({"roles": ["angle", ""]}, "plant.roles[0]", r"must be one of 'position', 'velocity' or '', got 'angle'$"),
    ({"state_units": ["rad"]}, "plant.state_units", r"must have one entry per state \(2\), got 1$"),
    ({"path": "nowhere.fmu"}, "plant.path", r"no FMU file at '.*nowhere.fmu'$"),
    ({"colour": "red"}, "plant.colour", r"unknown key"),
])
def test_bad_tables_name_the_key(paper, fmus, extra, key, message):
    with pytest.raises(ConfigError, match=message) as info:
        with_fmu(paper, fmus["both"], **extra)
    assert info.value.key == key


def test_event_indicators_are_refused_unless_ignored(paper, fmus):
    with pytest.raises(ConfigError, match=r"plant.ignore_events: the FMU declares 1 event indicator\(s\); the loop's fixed-step RK4 "
                                          r"does not locate events"):
        with_fmu(paper, fmus["events"])
    run = adaptfuzz.simulate(with_fmu(paper.with_overrides(SHORT), fmus["events"], ignore_events=True))
    np.testing.assert_allclose(run.x, adaptfuzz.simulate(paper.with_overrides(SHORT)).x, rtol=0, atol=ATOL)


def test_a_disturbance_without_an_fmu_input_stops_the_run_with_the_key(paper, fmus):
    cfg = copy.deepcopy(with_fmu(paper.with_overrides(SHORT), fmus["me"]).config)
    del cfg["plant"]["disturbance"]
    with pytest.raises(ConfigError, match=r"plant.disturbance: the experiment's disturbance is 0.0005 at t = 0.0005, "
                                          r"but no FMU input takes it"):
        adaptfuzz.simulate(Experiment.from_dict(cfg, paper.source))
    # without a disturbance the table needs no disturbance input
    del cfg["disturbance"]
    assert adaptfuzz.simulate(Experiment.from_dict(cfg, paper.source)).status == "ok"


def test_without_fmpy_the_error_names_the_extra(paper, fmus, monkeypatch):
    monkeypatch.setitem(sys.modules, "fmpy", None)
    with pytest.raises(ConfigError, match=r"an FMU plant needs fmpy: pip install 'adaptfuzz\[fmu\]'"):
        with_fmu(paper, fmus["both"])


def test_the_test_fmu_is_valid_and_carries_the_papers_parameters(fmus):
    from fmpy.validation import validate_fmu
    for path in fmus.values():
        assert validate_fmu(str(path)) == [], path
    md = fmpy.read_model_description(str(fmus["both"]))
    starts = {v.name: float(v.start) for v in md.modelVariables if v.causality == "parameter" and v.type == "Real"}
    assert starts == PAPER


# ------------------------------------------------------------------ co-simulation: the plant steps itself

def without_disturbance(exp: Experiment) -> Experiment:
    cfg = copy.deepcopy(exp.config)
    del cfg["disturbance"]
    return Experiment.from_dict(cfg, exp.source)


@pytest.mark.parametrize("substeps", [1, 10])
def test_the_paper_run_through_the_co_simulation_fmu_is_the_native_run(paper, fmus, substeps):
    """fmi2DoStep over each period with the held u: with the FMU's inner RK4 at the loop's step (its ``substeps``
    parameter equal to simulation.substeps) the run is the native run bit for bit (measured 0 over 20 s)."""
    base = without_disturbance(paper).with_overrides({"simulation.substeps": substeps})
    native = adaptfuzz.simulate(base)
    exp = with_fmu(base, fmus["cs"], parameters={"mp": 0.1, "substeps": substeps})
    plant = exp.built.plant.plant
    assert plant.advance is not None and exp.built.plant.kind == "fmu"
    run = adaptfuzz.simulate(exp)
    assert run.status == native.status == "ok"
    np.testing.assert_allclose(run.x, native.x, rtol=0, atol=ATOL)
    np.testing.assert_allclose(run.u, native.u, rtol=0, atol=ATOL)
    np.testing.assert_allclose(run.theta, native.theta, rtol=0, atol=ATOL)


def test_the_co_simulation_fmu_holds_the_disturbance_over_the_period(paper, fmus):
    """With the paper's disturbance the FMU takes d(t_k) held over the period, where the native loop evaluates d at
    its RK4 stages: the runs differ by the disturbance's sampling only (measured over these 5 s: largest
    |x_fmu - x_native| 2.4e-5 rad; over 20 s 3.2e-4 rad, where the native run with 10 substeps differs from its own
    1-substep run by 4.1e-4; steady RMS |e1| 8.16328e-4 against 8.16331e-4)."""
    short = paper.with_overrides(SHORT)
    native = adaptfuzz.simulate(short)
    run = adaptfuzz.simulate(with_fmu(short, fmus["both"], interface="co-simulation"))
    assert run.status == "ok"
    gap = np.max(np.abs(run.x - native.x))
    assert 0 < gap < 1e-4, gap
    assert run.metrics["rms_e1_steady"] == pytest.approx(native.metrics["rms_e1_steady"], rel=1e-3)


def test_compare_and_monte_carlo_through_the_co_simulation_fmu(paper, fmus, tmp_path):
    base = without_disturbance(paper.with_overrides(SHORT))
    rows_native, _ = compare(base, ["adaptive-fuzzy", "pid"], ["nominal", "saturation"])
    rows_fmu, _ = compare(with_fmu(base, fmus["cs"]), ["adaptive-fuzzy", "pid"], ["nominal", "saturation"])
    assert [(r["scenario"], r["controller"], r["status"]) for r in rows_fmu] == \
        [(r["scenario"], r["controller"], r["status"]) for r in rows_native]
    for a, b in zip(rows_fmu, rows_native):
        for k in ("rms_e1_steady", "max_abs_u", "iae", "tv_u"):
            assert a[k] == pytest.approx(b[k], rel=1e-9, abs=1e-15), (a["scenario"], a["controller"], k)
    study = {"runs": 4, "seed": 5, "vary_theta0_seed": True, "vary": {"plant.parameters.mp": {"uniform": [0.05, 0.3]}}}
    mc = montecarlo.load(with_fmu(base, fmus["cs"]), study=study)
    assert montecarlo.run(mc, tmp_path / "mc.sqlite", chunk=2) == {"done": 0, "ran": 4, "todo": 0}
    _, rows = montecarlo.read_rows(tmp_path / "mc.sqlite")
    assert len(rows) == 4 and all(r["status"] == "ok" for r in rows)
    for r in rows:
        p = r["params"]
        native = adaptfuzz.simulate(base.with_overrides({"plant.mp": p["plant.parameters.mp"], "controller.seed": p["controller.seed"]}))
        for k in ("rms_e1_steady", "max_abs_u", "iae"):
            assert r[k] == pytest.approx(native.metrics[k], rel=1e-9), (r["run"], k)


def test_runs_sharing_one_co_simulation_plant_each_continue_on_their_own_instance(paper, fmus):
    """simulate_many with one experiment three times (one FmuCoSimulation, rayon threads): each run's steps find the
    instance its last step left, and the results are the serial ones; so does a plant unpickled elsewhere."""
    exps = [with_fmu(without_disturbance(paper.with_overrides({**SHORT, "controller.seed": s})), fmus["cs"]) for s in range(2)]
    exps += [exps[0], exps[0]]
    serial = [adaptfuzz.simulate(e).x for e in exps]
    for r, x in zip(adaptfuzz.simulate_many(exps), serial):
        np.testing.assert_array_equal(r.x, x)
    plant = exps[1].built.plant.plant
    again = pickle.loads(pickle.dumps(plant))
    assert type(again.advance).__name__ == "FmuCoSimulation" and again.advance.state_vrs == plant.advance.state_vrs
    np.testing.assert_array_equal(again.advance(0.0, [0.2, 0.1], 1.5, 0.0, 1e-3), plant.advance(0.0, [0.2, 0.1], 1.5, 0.0, 1e-3))


def test_a_co_simulation_fmu_gives_no_derivative(paper, fmus):
    """The continuous mode, and designs on the plant's model, need x': the error says the FMU runs sampled only."""
    message = (r"plant.interface: a co-simulation FMU advances itself over each control period \(fmi2DoStep\) and gives no "
               r"x': it runs in the sampled-data mode only \(simulation.mode = \"sampled\"\)")
    cont = with_fmu(paper.with_overrides({**SHORT, "simulation.mode": "continuous"}), fmus["cs"])
    with pytest.raises(ConfigError, match=message):
        adaptfuzz.simulate(cont)
    plant = with_fmu(paper, fmus["cs"]).built.plant.plant
    with pytest.raises(ConfigError, match=message):
        plant.derivative([0.1, 0.0], 0.0)


@pytest.mark.parametrize("fmu, extra, key, message", [
    ("me", {"interface": "co-simulation"}, "plant.interface", r"the FMU has no co-simulation interface$"),
    ("cs", {"interface": "model-exchange"}, "plant.interface", r"the FMU has no model-exchange interface$"),
    ("cs", {"states": ["phi", "F"]}, "plant.states[1]", r"'F' is a input Real, not a Real output or local$"),
    ("cs", {"states": ["phi", "theta"]}, "plant.states[1]", r"the FMU has no variable 'theta'; its Real outputs: phi, omega$"),
    ("cs", {"states": ["phi", "phi"]}, "plant.states", r"lists a variable twice: \['phi', 'phi'\]$"),
    ("cs", {"ignore_events": True}, "plant.ignore_events", r"applies to model exchange only"),
])
def test_bad_co_simulation_tables_name_the_key(paper, fmus, fmu, extra, key, message):
    with pytest.raises(ConfigError, match=message) as info:
        with_fmu(paper, fmus[fmu], **extra)
    assert info.value.key == key


def test_state_variables_the_fmu_does_not_take_stop_the_run_with_the_key(paper, fmus):
    """der(phi) is computed by the FMU: setting it as a start value fails, and the run says which key to fix."""
    exp = with_fmu(without_disturbance(paper.with_overrides(SHORT)), fmus["cs"], states=["der(phi)", "omega"])
    with pytest.raises(ConfigError, match=r"plant.states: the FMU failed to initialise at x = \[") as info:
        adaptfuzz.simulate(exp)
    assert info.value.key == "plant.states"
