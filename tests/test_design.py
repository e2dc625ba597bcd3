"""Design maths: gains, P from the Lyapunov equation (mind the transpose), Table 1."""

import numpy as np
import pytest

from adaptfuzz import design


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
