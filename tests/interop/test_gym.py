"""Gymnasium interop: adaptfuzz's plants as environments, controllers as policies, environments as
plants of simulate and compare."""

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium", reason="gymnasium is not installed (pip install 'adaptfuzz[gym]')")

import adaptfuzz
import adaptfuzz.interop.gym as ag
from adaptfuzz import ConfigError, Experiment
from adaptfuzz._core import Settings, Signal
from adaptfuzz.studies.compare import compare
from gymnasium.utils.env_checker import check_env

IDS = ["adaptfuzz/Pendulum-v0", "adaptfuzz/CartPole-v0", "adaptfuzz/DcMotor-v0", "adaptfuzz/Experiment-v0"]


def _make(env_id, **kw):
    return gym.make(env_id, **({"experiment": "paper"} if env_id.endswith("Experiment-v0") else {}), **kw)


@pytest.mark.filterwarnings("ignore::UserWarning")
@pytest.mark.parametrize("env_id", IDS)
def test_registered_environments_pass_the_checker_and_vectorise(env_id):
    assert env_id in gym.registry
    env = _make(env_id)
    check_env(env.unwrapped)
    vec = gym.make_vec(env_id, num_envs=2, vectorization_mode="sync",
                       **({"experiment": "paper"} if env_id.endswith("Experiment-v0") else {}))
    obs, _ = vec.reset(seed=3)
    obs2, reward, term, trunc, _ = vec.step(np.zeros((2, 1)))
    assert obs.shape == obs2.shape == (2,) + env.observation_space.shape and reward.shape == (2,)
    assert np.all(reward <= 0)


def test_the_experiment_environment_with_the_paper_controller_is_the_paper_run():
    exp = Experiment.load("paper").with_overrides({"simulation.t_end": 3.0, "metrics.steady_from": 1.0})
    r = adaptfuzz.simulate(exp)               # before the controller below is stepped
    env = gym.make("adaptfuzz/Experiment-v0", experiment=exp, init_noise=0.0, max_input=1e3)
    c = exp.built.controller.controller
    obs, info = env.reset(seed=0)
    xs, us = [info["x"]], []
    while True:
        u = c.step(obs[2:], ts=1e-3)     # observation = [y, e]
        us.append(u)
        obs, reward, term, trunc, info = env.step([u])
        xs.append(info["x"])
        if term or trunc:
            break
    assert not term and len(xs) == len(r.t)
    np.testing.assert_allclose(np.array(xs), r.x, rtol=0, atol=1e-9)
    np.testing.assert_allclose(us, r.u[:-1], rtol=0, atol=1e-9)


def test_the_environment_applies_the_experiments_actuator_and_ends_on_its_bounds():
    exp = Experiment.load("paper").with_overrides({"actuator": {"saturation": 2.0, "delay": 1}})
    env = gym.make("adaptfuzz/Experiment-v0", experiment=exp)
    assert env.action_space.high[0] == 2.0
    env.reset(seed=1)
    _, _, _, _, info = env.step([5.0])
    assert info["u"] == 0.0                     # one period of delay
    _, _, _, _, info = env.step([-5.0])
    assert info["u"] == 2.0                     # the first command, clipped to the action space
    for _ in range(5000):
        _, _, term, _, info = env.step([2.0])
        if term:
            break
    assert term and abs(info["x"][0]) > np.pi / 2


def test_policy_actions_lie_in_the_action_space():
    env = gym.make("InvertedPendulum-v5")
    pol = ag.policy(env)
    assert pol.ts == pytest.approx(0.04) and pol.cart == (0, 2) and pol.direction == -1.0
    obs, _ = env.reset(seed=0)
    for _ in range(50):
        a = pol(obs)
        assert env.action_space.contains(a)
        obs, *_ = env.step(a)
    theta = pol.controller.theta.copy()
    pol.reset()
    assert not np.array_equal(theta, pol.controller.theta)
    np.testing.assert_array_equal(pol.controller.theta, pol.controller.theta0)


def test_policy_options_are_the_builders_and_errors_name_them():
    env = gym.make("Pendulum-v1")
    pol = ag.policy(env, angle=lambda o: float(np.arctan2(o[1], o[0])), rate=2, sets=3, theta0="zeros", b_hat=-1.0)
    assert pol.controller.fls.n_rules == 9 and pol.controller.b_hat == -1.0
    with pytest.raises(ConfigError, match="angle: missing"):
        ag.policy(gym.make("MountainCarContinuous-v0"))
    with pytest.raises(ConfigError, match="controller.gama: unknown key"):
        ag.policy(env, gama=1.0)
    with pytest.raises(ConfigError, match="env: needs Box observation and action spaces"):
        ag.policy(gym.make("CartPole-v1"), angle=2, rate=3)


class _TwoActions(gym.Env):
    """A stand-in environment with a two-entry action space of unequal bounds (never stepped)."""

    observation_space = gym.spaces.Box(-np.inf, np.inf, shape=(4,), dtype=np.float64)
    action_space = gym.spaces.Box(np.array([-1.0, -0.5], np.float32), np.array([1.0, 2.0], np.float32), dtype=np.float32)
    dt = 0.02


def _policy_case(case):
    if case == "pendulum-preset":
        return gym.make("Pendulum-v1"), {}
    if case == "pendulum-callable":
        return gym.make("Pendulum-v1"), dict(angle=lambda o: float(np.arctan2(o[1], o[0])), rate=2)
    if case == "inverted-pendulum-preset":
        pytest.importorskip("mujoco")
        return gym.make("InvertedPendulum-v5"), {}
    if case == "two-actions-cart":
        return _TwoActions(), dict(angle=0, rate=1, cart=(2, 3), direction=-1, sets=3, theta0="zeros", gamma=10.0)
    return _TwoActions(), dict(angle=ag.Atan2(sin=0, cos=2), rate=lambda o: 2.0 * o[1], sets=3, gamma=10.0)


@pytest.mark.parametrize("case", ["pendulum-preset", "pendulum-callable", "inverted-pendulum-preset", "two-actions-cart",
                                  "two-actions-atan2-callable-rate"])
def test_policy_is_the_plain_reading_of_the_observation(case):
    # the compiled per-call path against the rule written plainly: e = [angle - x*_angle, rate], u = direction *
    # step(e), every entry of the action u clipped into the space; on arrays, lists and tuples alike
    import copy

    env, kwargs = _policy_case(case)
    pol = ag.policy(env, **kwargs)
    twin = copy.deepcopy(pol.controller)
    space = env.action_space
    rng = np.random.default_rng(1)
    previous = None
    for k in range(60):
        scale = 3.0 if k % 10 == 9 else 0.4            # now and then far enough to saturate
        obs = rng.uniform(-scale, scale, env.observation_space.shape).astype(env.observation_space.dtype)
        given = (obs, obs.tolist(), tuple(obs.tolist()))[k % 3]
        angle, rate = pol.angle, pol.rate
        e = [(angle(given) if callable(angle) else float(obs[angle])) - pol.reference(obs),   # a function gets
             float(rate(given)) if callable(rate) else float(obs[rate])]                       # the obs as given
        expected = np.clip(np.full(space.shape, pol.direction * twin.step(e, ts=pol.ts)), space.low, space.high)
        a = pol(given)
        assert a.dtype == space.dtype and a.shape == space.shape and space.contains(a)
        np.testing.assert_array_equal(a, expected.astype(space.dtype))
        if previous is not None:                        # a fresh array each call: an earlier action is kept
            assert a is not previous[0] and np.array_equal(previous[0], previous[1])
        previous = (a, a.copy())
    np.testing.assert_array_equal(pol.controller.theta, twin.theta)


def test_atan2_reads_the_angle_from_its_cosine_and_sine():
    assert ag.Atan2(sin=1, cos=0)(np.array([np.cos(2.5), np.sin(2.5), 0.0], dtype=np.float32)) == pytest.approx(2.5, abs=1e-6)
    assert ag.PRESETS["Pendulum-v1"]["angle"] == ag.Atan2(sin=1, cos=0)


def _successes(env_id, seeds, reset_options=None):
    env = gym.make(env_id)
    pol = ag.policy(env)
    wins = 0
    for seed in seeds:
        obs, _ = env.reset(seed=seed, options=reset_options)
        pol.reset()
        while True:
            obs, _, term, trunc, _ = env.step(pol(obs))
            if term or trunc:
                break
        wins += (not term) and (env_id != "Pendulum-v1" or abs(np.arctan2(obs[1], obs[0])) < 0.05)
    return wins


def test_balancing_classic_control_pendulum():
    # upright within 0.05 rad at the end of the 200-step episode, from |theta|, |theta'| <= 0.3
    assert _successes("Pendulum-v1", range(20), {"x_init": 0.3, "y_init": 0.3}) == 20


def test_balancing_mujoco_inverted_pendulum():
    pytest.importorskip("mujoco")
    assert _successes("InvertedPendulum-v5", range(10)) == 10      # 1000 steps without termination


def test_an_environment_is_a_plant_of_simulate_and_of_compare():
    env = gym.make("Pendulum-v1")
    c = adaptfuzz.build_controller(**ag.PRESETS["Pendulum-v1"]["options"])
    s = Settings(ts=0.05, t_end=10.0, tracked=[0, 1], wrap=[0])
    r = adaptfuzz.simulate(plant=ag.plant(env), controller=c, reference=Signal.constant(0.0), settings=s, x0=[0.3, 0.0],
                           steady_from=5.0)
    assert r.ok and r.metrics["rms_e1_steady"] < 0.02
    # the same run as the policy on the same environment (its observation is float32, hence the tolerance)
    env2 = gym.make("Pendulum-v1")
    pol = ag.policy(env2)
    obs, _ = env2.reset(seed=0)
    env2.unwrapped.state = np.array([0.3, 0.0])
    obs = env2.unwrapped._get_obs()
    for k in range(len(r.t) - 1):
        a = pol(obs)
        assert a[0] == pytest.approx(np.clip(r.u[k], -2, 2), abs=1e-4)
        obs, *_ = env2.step(a)
    with pytest.raises(ConfigError, match="simulation.ts: must be the environment's step time 0.05 s"):
        adaptfuzz.simulate(plant=ag.plant(env), controller=c, reference=Signal.constant(0.0),
                           settings=Settings(ts=0.01, t_end=1.0, tracked=[0, 1]), x0=[0.3, 0.0], steady_from=0.5)

    cfg = {"name": "gym-pendulum",
           "plant": {"type": "gymnasium", "id": "Pendulum-v1", "tracked": [0, 1], "angles": [0], "bounds": [[0, 3.0]]},
           "reference": {"type": "constant", "value": 0.0}, "initial": {"x0": [0.3, 0.0]},
           "controller": {"type": "adaptive-fuzzy", "gamma": 50.0, "theta0": "table",
                          "design": {"poles": [-3.0, -3.0], "q": [10.0, 1.0]}, "fuzzy": {"sets": 5, "spans": [0.5, 3.0]}},
           "simulation": {"ts": 0.05, "t_end": 10.0}, "metrics": {"steady_from": 5.0}}
    exp = Experiment.from_dict(cfg, source="gym-pendulum")
    np.testing.assert_allclose(adaptfuzz.simulate(exp).x, r.x, rtol=0, atol=1e-12)
    rows, _ = compare(exp, ["adaptive-fuzzy", "pid"], scenarios=("nominal", "noise", "saturation"))
    assert [(row["scenario"], row["controller"]) for row in rows][:2] == [("nominal", "adaptive-fuzzy"), ("nominal", "pid")]
    assert rows[0]["status"] == "ok" and rows[0]["rms_e1_steady"] < 0.02
    with pytest.raises(ConfigError, match="gym-pendulum: plant.id: gymnasium.make\\('NoSuchEnv-v0'\\) failed"):
        Experiment.from_dict({**cfg, "plant": {"type": "gymnasium", "id": "NoSuchEnv-v0"}}, source="gym-pendulum")
