"""Design maths: gains, P from the Lyapunov equation (mind the transpose), Table 1; linearisations
that refuse a derivative which jumps or kinks at the point; the order budget."""

import numpy as np
import pytest

from adaptfuzz import Experiment, design
from adaptfuzz.errors import DesignError


def test_gains_place_the_poles():
    for poles in ([-5, -5], [-1, -2, -3], [-2 + 1j, -2 - 1j]):
        k = design.gains_from_poles(poles)
        eig = np.linalg.eigvals(design.companion_matrix(k))
        np.testing.assert_allclose(np.sort_complex(eig), np.sort_complex(np.asarray(poles, complex)), atol=1e-6)
    np.testing.assert_allclose(design.gains_from_poles([-5, -5]), [25, 10])


def test_p_solves_the_lyapunov_equation_not_its_transpose():
    a = design.companion_matrix([25, 10])
    q = np.diag([100.0, 1.0])
    p = design.lyapunov_p(a, q)
    np.testing.assert_allclose(a.T @ p + p @ a, -q, atol=1e-10)
    np.testing.assert_allclose(p, p.T)
    assert np.all(np.linalg.eigvalsh(p) > 0)
    # the paper's example values (derived by hand): p12 = q1 / (2 k1), p22 = (q2 + 2 p12) / (2 k2)
    assert p[0, 1] == pytest.approx(100 / 50)
    assert p[1, 1] == pytest.approx((1 + 4) / 20)


def test_lqr_gains_make_a_hurwitz():
    k = design.lqr_gains([100.0, 1.0], r=0.1)
    assert np.all(np.linalg.eigvals(design.companion_matrix(k)).real < 0)
    # scalar chain of two integrators: k1 = sqrt(q1 / r)
    assert k[0] == pytest.approx(np.sqrt(100 / 0.1), rel=1e-9)


@pytest.mark.parametrize("kw,msg", [
    (dict(poles=[1.0, -5.0]), "poles: must all have negative real parts"),
    (dict(poles=[-1.0]), "poles: must have 2 values"),
    (dict(poles=[-1, -2], q=[1.0, -1.0]), "q: Q must be positive definite"),
    (dict(poles=[-1, -2], q=[[1, 0.5], [0.4, 1]]), "q: must be symmetric"),
    (dict(lqr_q=[1.0, 1.0], lqr_r=0.0), "r: must be > 0"),
    (dict(poles=[-1 + 1j, -2]), "poles: complex poles must come in conjugate pairs"),
])
def test_design_errors(kw, msg):
    with pytest.raises(design.DesignError, match=msg):
        design.error_dynamics(2, **kw)


def test_table1_maps_to_minus_u_labels():
    th = design.table_to_theta(scale=2.0).reshape(5, 5)  # [i_e1, i_e2]
    # centre cell Z -> 0; e1 = PL, e2 = PL (label PL) -> u = -2 * 2
    assert th[2, 2] == 0
    assert th[4, 4] == -4.0
    # e1 = NL, e2 = NL -> NL -> u = +4: push back up
    assert th[0, 0] == 4.0
    # e1 = NL, e2 = PL -> Z (top-left of the printed table)
    assert th[0, 4] == 0.0
    with pytest.raises(design.DesignError, match="row 1, column 2: unknown label 'XX'"):
        design.table_to_theta([["Z", "XX"]], scale=1.0)


# ------------------------------------------------------------------ python-control objects

def _control():
    return pytest.importorskip("control", reason="python-control is not installed (pip install 'adaptfuzz[control]')")


def _plants():
    from adaptfuzz._core import CartPole, CompanionPlant, DcMotor, Pendulum
    return [(Pendulum(), None), (Pendulum(), [0.3, 0.1]), (CartPole(), [0.0, 0.0, 0.05, 0.0]), (DcMotor(), None),
            (CompanionPlant(a=[-1.0, 0.5], functions=["sin", "identity"], b=-2.0), [0.2, 0.0])]


@pytest.mark.parametrize("k", range(5))
def test_statespace_is_the_linearisation_of_every_core_plant(k):
    ct = _control()
    plant, x_eq = _plants()[k]
    ss = design.statespace(plant, x_eq, 0.5)
    a, b = design.linearise(plant, x_eq, 0.5)
    assert isinstance(ss, ct.StateSpace) and ss.isctime(strict=True)
    np.testing.assert_array_equal(ss.A, a)
    np.testing.assert_array_equal(ss.B, b)
    np.testing.assert_array_equal(ss.C, np.eye(plant.dim))
    np.testing.assert_array_equal(ss.D, np.zeros((plant.dim, 1)))
    assert ss.input_labels == ["u"]
    assert ss.state_labels == ss.output_labels == [s.replace(" ", "_") for s in plant.state_names]


def test_lqr_on_a_statespace_is_python_controls_and_the_matrices():
    ct = _control()
    from adaptfuzz._core import CartPole, Pendulum
    for plant, q in [(Pendulum(), [100.0, 1.0]), (CartPole(), [1.0, 1.0, 10.0, 1.0])]:
        x_eq = None if plant.dim == 2 else [0.0, 0.0, 0.0, 0.0]
        ss = design.statespace(plant, x_eq)
        a, b = design.linearise(plant, x_eq)
        k = design.lqr(ss, q, 0.01)
        np.testing.assert_allclose(k, np.ravel(ct.lqr(ss, np.diag(q), 0.01)[0]), rtol=1e-9)
        np.testing.assert_array_equal(k, design.lqr(a, b, q, 0.01))
        np.testing.assert_array_equal(k, design.lqr(ss, q=q, r=0.01))
        np.testing.assert_array_equal(k, design.lqr(ss, q, r=0.01))
        np.testing.assert_array_equal(design.lqr(ss, np.diag(q)), design.lqr(a, b, q, 1.0))   # r defaults to 1
        assert np.all(np.linalg.eigvals(a - b @ k[None, :]).real < 0)


def test_place_on_a_statespace_matches_python_control_and_takes_repeated_poles():
    ct = _control()
    from adaptfuzz._core import CartPole, Pendulum
    ss = design.statespace(Pendulum())
    for poles in ([-3.0, -4.0], [-2.0 + 1.0j, -2.0 - 1.0j]):
        k = design.place(ss, poles)
        np.testing.assert_allclose(k, np.ravel(ct.place(ss.A, ss.B, poles)), rtol=1e-9)
        np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(ss.A - ss.B @ k[None, :])),
                                   np.sort_complex(np.asarray(poles, complex)), atol=1e-9)
    # a repeated pole, which control.place (scipy's place_poles) refuses for one input: Ackermann's formula
    np.testing.assert_allclose(design.place(ss, [-3.0, -3.0]), np.ravel(ct.acker(ss.A, ss.B, [-3.0, -3.0])), rtol=1e-12)
    cp = design.statespace(CartPole())
    poles = [-1.0, -2.0, -3.0, -4.0]
    np.testing.assert_allclose(design.place(cp, poles), np.ravel(ct.place(cp.A, cp.B, poles)), rtol=1e-8)
    # on the chain of integrators, the gains of the companion form
    chain = ct.ss(design.companion_matrix(np.zeros(3)), design.input_matrix(3), np.eye(3), np.zeros((3, 1)))
    np.testing.assert_allclose(design.place(chain, [-1.0, -2.0, -5.0]), design.gains_from_poles([-1.0, -2.0, -5.0]), rtol=1e-12)
    # the matrices, and a discrete-time system (the poles inside the unit circle are the user's choice)
    np.testing.assert_array_equal(design.place(ss.A, ss.B, [-3.0, -4.0]), design.place(ss, [-3.0, -4.0]))
    d = ct.c2d(ss, 0.01)
    k = design.place(d, [0.9, 0.8])
    np.testing.assert_allclose(np.sort(np.linalg.eigvals(d.A - d.B @ k[None, :]).real), [0.8, 0.9], atol=1e-9)


def test_design_on_systems_errors_name_the_input():
    ct = _control()
    from adaptfuzz._core import Pendulum
    ss = design.statespace(Pendulum())
    two = ct.ss(ss.A, np.hstack([ss.B, ss.B]), np.eye(2), np.zeros((2, 2)))
    uncontrollable = ct.ss(np.diag([-1.0, 2.0]), [[0.0], [1.0]], np.eye(2), np.zeros((2, 1)))
    nonlinear = ct.nlsys(lambda t, x, u, params: -x, None, inputs=1, states=1)
    for call, msg in [
        (lambda: design.lqr(ct.c2d(ss, 0.01), [1.0, 1.0]), r"^system: must be continuous-time \(dt = 0\) for the continuous-time LQR, got dt = 0.01$"),
        (lambda: design.lqr(two, [1.0, 1.0]), r"^system: must have one input, got 2$"),
        (lambda: design.lqr(nonlinear, [1.0]), r"^system: NonlinearIOSystem is not a StateSpace: linearise"),
        (lambda: design.place(ct.tf([1.0], [1.0, 1.0]), [-1.0]), r"^system: TransferFunction is not a StateSpace"),
        (lambda: design.lqr(ss, [1.0, 1.0], 1.0, r=2.0), r"^r: given twice"),
        (lambda: design.lqr(ss), r"^q: missing"),
        (lambda: design.lqr(ss.A, q=[1.0, 1.0]), r"^b: missing"),
        (lambda: design.place(ss, [-1.0]), r"^poles: must have 2 values \(one per state\), got 1$"),
        (lambda: design.place(ss, [-1.0, -2.0], poles=[-1.0, -2.0]), r"^poles: given twice"),
        (lambda: design.place(ss), r"^poles: missing"),
        (lambda: design.place(ss, [-1.0 + 1.0j, -2.0]), r"^poles: complex poles must come in conjugate pairs$"),
        (lambda: design.place(uncontrollable, [-1.0, -2.0]), r"^system: \(A, B\) is not controllable: the controllability matrix has rank 1 < 2$"),
        (lambda: design.place(uncontrollable.A, uncontrollable.B, [-1.0, -2.0]), r"^b: \(A, B\) is not controllable"),
        (lambda: design.place(two.A, two.B, [-1.0, -2.0]), r"^b: A must be n x n and B n x 1 \(one input\), got A \(2, 2\) and B \(2, 2\)$"),
    ]:
        with pytest.raises(design.DesignError, match=msg):
            call()


def test_design_imports_python_control_only_when_asked(monkeypatch):
    import subprocess
    import sys
    code = "import sys, adaptfuzz.design; assert 'control' not in sys.modules, 'imported at module import'"
    subprocess.run([sys.executable, "-c", code], check=True)
    from adaptfuzz._core import Pendulum
    monkeypatch.setitem(sys.modules, "control", None)     # as if not installed
    with pytest.raises(ImportError, match=r"^control is needed here and is not installed: pip install 'adaptfuzz\[control\]'"):
        design.statespace(Pendulum())
    a, b = design.linearise(Pendulum())           # the matrices need no python-control
    assert design.place(a, b, [-3.0, -4.0]).shape == (2,) and design.lqr(a, b, [1.0, 1.0], 1.0).shape == (2,)


# ------------------------------------------------------------------ non-smooth plants and the order budget

def test_a_jump_at_the_point_is_refused_with_the_way_out():
    from adaptfuzz._core import Pendulum, StribeckFriction
    plant = Experiment.load("paper").built.plant.plant     # Stribeck hinge friction: sign(velocity) jumps at 0
    with pytest.raises(DesignError, match=r"^plant: d angular velocity' / d angular velocity is not defined at angular "
                                          r"velocity = 0: the derivative jumps or kinks there .*friction='remove'"):
        design.linearise(plant)
    a, b = design.linearise(plant, friction="remove")
    a0, b0 = design.linearise(plant.without_friction())
    np.testing.assert_array_equal(a, a0)
    np.testing.assert_array_equal(b, b0)
    assert abs(a[1, 1]) < 1.0                              # not the -482,927 of a difference across the jump
    # off the jump the friction is smooth, and its slope is part of the linearisation
    a1, _ = design.linearise(Pendulum(friction=StribeckFriction(fc=0.1, fv=0.05, fs=0.02, vs=0.1)), [0.0, 0.5])
    np.testing.assert_allclose(a1, design.linearise(Pendulum(friction=StribeckFriction(fc=0.1, fv=0.05, fs=0.02, vs=0.1)),
                                                    [0.0, 0.5], h=1e-5)[0], rtol=1e-4, atol=1e-6)


def test_statespace_refuses_the_paper_plant_and_takes_its_frictionless_model():
    _control()
    plant = Experiment.load("paper").built.plant.plant
    with pytest.raises(DesignError, match=r"^plant: .* is not defined at angular velocity = 0"):
        design.statespace(plant)
    ss = design.statespace(plant, friction="remove")
    np.testing.assert_array_equal(ss.A, design.linearise(plant.without_friction())[0])


@pytest.mark.parametrize("offset", [0.0, 0.7, -1.3])
def test_a_kink_of_a_python_plant_is_refused(offset):
    from adaptfuzz._core import PythonPlant
    kinked = PythonPlant(lambda t, x, u, d: [x[1], -abs(x[0] - offset) + u], dim=2)
    with pytest.raises(DesignError, match=r"^plant: d x2' / d x1 is not defined at x1 = "):
        design.linearise(kinked, [offset, 0.0])
    a, _ = design.linearise(kinked, [offset + 0.5, 0.0])   # smooth there: slope -1
    np.testing.assert_allclose(a, [[0.0, 1.0], [-1.0, 0.0]], atol=1e-8)


@pytest.mark.parametrize(("kw", "message"), [
    ({"friction": "ignore"}, r"^friction: must be 'refuse' or 'remove', got 'ignore'$"),
    ({"h": 0.0}, r"^h: must be a finite difference step > 0, got 0.0$"),
    ({"h": True}, r"^h: must be a finite difference step > 0, got True$"),
    ({"x_eq": [0.0]}, r"^x_eq: must have 2 values \(the plant's states\), got shape \(1,\)$"),
])
def test_linearise_checks_its_arguments(kw, message):
    from adaptfuzz._core import Pendulum
    with pytest.raises(DesignError, match=message):
        design.linearise(Pendulum(), **kw)


@pytest.mark.parametrize(("n", "message"), [
    (10 ** 6, r"^n: an error dynamics of order 1e\+06 would solve 1e\+06 x 1e\+06 matrix equations \(about 1e\+18 "
              r"operations\), over the order budget of 100: use a lower order, or raise ADAPTFUZZ_MAX_ORDER$"),
    (101, r"^n: an error dynamics of order 101 would solve"),
    (0, r"^n: must be >= 1 \(the order\), got 0$"),
    (-3, r"^n: must be >= 1 \(the order\), got -3$"),
    (True, r"^n: must be a whole number >= 1 \(the order\), got bool True$"),
    (2.0, r"^n: must be a whole number >= 1 \(the order\), got float 2.0$"),
    ("2", r"^n: must be a whole number >= 1 \(the order\), got str '2'$"),
])
def test_the_design_order_is_sized_before_any_work(n, message):
    with pytest.raises(DesignError, match=message):
        design.error_dynamics(n, poles=[-1.0] * 3)


def test_the_order_budget_is_raised_by_its_variable(monkeypatch):
    monkeypatch.setenv("ADAPTFUZZ_MAX_ORDER", "2")
    with pytest.raises(DesignError, match=r"^n: an error dynamics of order 3 .* over the order budget of 2"):
        design.error_dynamics(3, poles=[-1.0] * 3)
    monkeypatch.setenv("ADAPTFUZZ_MAX_ORDER", "many")
    with pytest.raises(DesignError, match=r"^ADAPTFUZZ_MAX_ORDER: must be a whole number, got 'many'$"):
        design.error_dynamics(2, poles=[-1.0] * 2)
    monkeypatch.setenv("ADAPTFUZZ_MAX_ORDER", "3")
    assert design.error_dynamics(3, poles=[-1.0, -2.0, -3.0]).p.shape == (3, 3)
