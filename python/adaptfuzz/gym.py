"""adaptfuzz with Gymnasium (extra ``adaptfuzz[gym]``): ``adaptfuzz.gym.policy(env, ...)`` and the
environments ``adaptfuzz/Pendulum-v0``, ``adaptfuzz/CartPole-v0``, ``adaptfuzz/DcMotor-v0`` and
``adaptfuzz/Experiment-v0``, registered on import. The implementation and its documentation are
in :mod:`adaptfuzz.interop.gym`; docs/interop.md has the examples."""

from .interop.gym import ENV_IDS, PRESETS, AdaptfuzzEnv, Atan2, GymStepper, Policy, plant, policy, register_envs

register_envs()

__all__ = ["policy", "Policy", "Atan2", "PRESETS", "AdaptfuzzEnv", "ENV_IDS", "plant", "register_envs", "GymStepper"]
