"""The controller comparison (``adaptfuzz compare``): one experiment, several controllers, the packaged real-world scenarios.

Each (scenario, controller) pair is one run of the same loop. Scenarios perturb the *plant* only;
the model-based controllers keep designing on the nominal plant (``controller.model`` is set to the
experiment's unperturbed plant table), as a real controller designed on a datasheet would:

- ``nominal``: the experiment as written;
- ``mass+50%``: pole mass mp x 1.5;
- ``friction-x3``: every eq. (25) level (fc, fv, fs) of every friction table of the plant x 3;
  on a plant that has no pole mass (a DC motor, a companion-form or Python plant, an FMU) or no
  friction level to scale, these two are a ConfigError naming the scenario and the plant rather
  than a run equal to the nominal one (an FMU's parameters are varied by name in a study:
  ``plant.parameters.NAME``);
- ``noise``: seeded Gaussian measurement noise, std 0.002 on positions/angles and 0.02 on
  their rates (by the state's role, ``PlantBuild.roles``), seed 1;
- ``saturation``: actuator saturation at 10 (the plant's input unit); PID's anti-windup limit
  u_max is set to the same value.

Outputs: ``metrics.csv`` and ``metrics.md`` (status, the success verdict of the experiment's
``[metrics]`` bounds and the metrics of `adaptfuzz.metrics.compute`, ``u2_integral`` shown as
``control_energy`` = integral of u^2 dt),
one overlay figure per scenario (e1 and u of every controller) and, on a cart-pole, a strip of
frames of each nominal run. Same experiment, same seeds: same numbers.
"""

from __future__ import annotations

import copy
import csv
import math
from pathlib import Path

from ..config import ConfigError, Experiment
from ..config.values import as_number
from ..metrics import KEYS

SCENARIOS = ("nominal", "mass+50%", "friction-x3", "noise", "saturation")
SATURATION = 10.0

#: Controller tables used when the experiment's own controller is of another type. Tuned on the
#: paper's pendulum (Table 2; upright linearisation x2' = 15.78 x1 + 1.463 u).
PRESETS: dict[str, dict] = {
    "adaptive-fuzzy": {"type": "adaptive-fuzzy", "gamma": 3000.0, "b_hat": 1.0, "theta0": "random", "theta0_scale": 0.01,
                       "seed": 1, "design": {"poles": [-5.0, -5.0], "q": [100.0, 1.0]},
                       "fuzzy": {"sets": 5, "spans": [0.5, 2.0], "tnorm": "product"}},
    "hybrid": {"type": "hybrid", "gamma": 3000.0, "b_hat": 1.0, "theta0": "random", "theta0_scale": 0.01, "seed": 1,
               "kp": 40.0, "kd": 8.0, "design": {"poles": [-5.0, -5.0], "q": [100.0, 1.0]},
               "fuzzy": {"sets": 5, "spans": [0.5, 2.0], "tnorm": "product"}},
    "pid": {"type": "pid", "kp": 400.0, "ki": 400.0, "kd": 40.0, "tt": 0.1},
    "lqr": {"type": "lqr", "q": [100.0, 1.0], "r": 0.01},
    "sliding-mode": {"type": "sliding-mode", "lambda": 5.0, "k": 30.0, "phi": 0.1},
    "feedback-linearization": {"type": "feedback-linearization", "design": {"poles": [-20.0, -20.0]}},
    "wang": {"type": "wang", "sets": 7, "span": ["pi/4", "pi/4"], "gamma": 1000.0, "radius": 100.0, "f_upper": 16.0,
             "b_lower": 1.1, "v_bar": 1.0, "design": {"poles": [-1.0, -2.0], "q": [10.0, 10.0]}},
}
MODEL_BASED = ("lqr", "sliding-mode", "feedback-linearization", "swing-up")
FRICTION_KEYS = ("friction", "wheel_friction", "hinge_friction")


#: Measurement noise std of the ``noise`` scenario by a state's role (PlantBuild.roles): positions
#: and angles, their rates; other states (a current, a bristle deflection) are not measured noisily.
NOISE_STD = {"position": 0.002, "velocity": 0.02}


def _level(v, key: str, exp: Experiment) -> float:
    x = as_number(v)
    if x is None:
        raise ConfigError(key, f"expected a number, got {v!r}", exp.source)
    return x


def controller_table(exp: Experiment, name: str) -> dict:
    """The controller table a comparison runs under a name.

    Parameters
    ----------
    exp : Experiment
        The experiment compared.
    name : str
        A controller type: the experiment's own controller when it is of that type, else the table
        of `PRESETS`.

    Returns
    -------
    dict
        A copy of the controller table.

    Raises
    ------
    ConfigError
        When ``name`` is neither the experiment's controller type nor a preset.
    """
    own = exp.config.get("controller", {})
    if own.get("type") == name:
        return copy.deepcopy(own)
    if name not in PRESETS:
        raise ConfigError("--controllers", f"unknown controller {name!r}; expected one of {', '.join(sorted(PRESETS))}")
    return copy.deepcopy(PRESETS[name])


def _inapplicable(exp: Experiment, scenario: str, what: str) -> ConfigError:
    """The error of a scenario that cannot perturb the experiment's plant."""
    tbl = exp.config.get("plant", {})
    plant = f"{tbl.get('type', 'pendulum')!r}" + (f" ({tbl['path']})" if tbl.get("type") == "fmu" and "path" in tbl else "")
    hint = "; vary the FMU's parameters by name in a study (plant.parameters.NAME)" if tbl.get("type") == "fmu" else ""
    return ConfigError("--scenarios", f"scenario {scenario!r} {what}, which the {plant} plant of {exp.name!r} does not have: "
                                      f"leave the scenario out{hint}", exp.source)


def _friction_levels(plant: dict) -> list[tuple[str, str]]:
    return [(k, lvl) for k in FRICTION_KEYS if isinstance(plant.get(k), dict) for lvl in ("fc", "fv", "fs") if lvl in plant[k]]


def inapplicable(exp: Experiment, scenario: str) -> str | None:
    """What a scenario perturbs that the experiment's plant does not have, if anything.

    Parameters
    ----------
    exp : Experiment
        The experiment compared.
    scenario : str
        One of `SCENARIOS`.

    Returns
    -------
    str or None
        None when the scenario applies; else what it scales ("scales the pole mass mp", ...).
    """
    if scenario == "mass+50%" and "mp" not in exp.built.plant.plant.arguments:
        return "scales the pole mass mp"
    if scenario == "friction-x3" and not _friction_levels(exp.config.get("plant", {})):
        return f"scales the friction levels fc, fv, fs of a friction table ({', '.join(FRICTION_KEYS)})"
    return None


def scenario_config(exp: Experiment, scenario: str, controller: dict) -> dict:
    """The experiment's configuration for one scenario and controller table.

    Model-based controllers design on the nominal plant (``controller.model`` is set to it when
    the table has none); the scenario perturbs the plant, sensor or actuator only.

    Parameters
    ----------
    exp : Experiment
        The experiment compared.
    scenario : str
        One of `SCENARIOS`.
    controller : dict
        The controller table (`controller_table`).

    Returns
    -------
    dict
        A new configuration.

    Raises
    ------
    ConfigError
        When the scenario is unknown, cannot perturb the plant (``mass+50%`` on a plant without a
        pole mass, ``friction-x3`` on one without a friction level) or a perturbed value is no number.
    """
    cfg = copy.deepcopy(exp.config)
    nominal_plant = copy.deepcopy(cfg["plant"])
    ctl = copy.deepcopy(controller)
    if ctl.get("type") in MODEL_BASED and "model" not in ctl:
        ctl["model"] = nominal_plant
    cfg["controller"] = ctl
    plant = cfg["plant"]
    missing = inapplicable(exp, scenario)
    if missing:
        raise _inapplicable(exp, scenario, missing)
    if scenario == "nominal":
        pass
    elif scenario == "mass+50%":
        plant["mp"] = 1.5 * _level(plant.get("mp", 0.1), "plant.mp", exp)
    elif scenario == "friction-x3":
        for k, lvl in _friction_levels(plant):
            plant[k][lvl] = 3.0 * _level(plant[k][lvl], f"plant.{k}.{lvl}", exp)
    elif scenario == "noise":
        std = [NOISE_STD.get(role, 0.0) for role in exp.built.plant.roles]
        cfg["sensor"] = {**cfg.get("sensor", {}), "noise_std": std, "seed": 1}
    elif scenario == "saturation":
        cfg["actuator"] = {**cfg.get("actuator", {}), "saturation": SATURATION}
        if ctl.get("type") == "pid":
            ctl["u_max"] = SATURATION
    else:
        raise ConfigError("--scenarios", f"unknown scenario {scenario!r}; expected one of {', '.join(SCENARIOS)}")
    return cfg


def compare(experiment: Experiment | str, controllers, scenarios=None):
    """Run every (scenario, controller) pair.

    Parameters
    ----------
    experiment : Experiment or str
        The experiment, or a packaged name or TOML path.
    controllers : iterable of str
        Controller types (`controller_table`).
    scenarios : iterable of str, optional
        The scenarios to run; a named scenario that cannot perturb the plant is an error. Default:
        every scenario of `SCENARIOS` that applies to the plant (`inapplicable`).

    Returns
    -------
    rows : list of dict
        One per run, in order: scenario, controller, status and the metrics of `adaptfuzz.metrics.KEYS`.
    results : dict of (str, str) to Result
        The runs by (scenario, controller).

    Raises
    ------
    ConfigError
        When a controller or scenario is unknown, or a configuration is invalid.

    Examples
    --------
    >>> from adaptfuzz.studies.compare import compare
    >>> rows, results = compare("paper", ["adaptive-fuzzy", "pid"], scenarios=["nominal"])
    >>> [(r["controller"], r["status"]) for r in rows]
    [('adaptive-fuzzy', 'ok'), ('pid', 'ok')]
    """
    from ..simulation import simulate

    exp = experiment if isinstance(experiment, Experiment) else Experiment.load(experiment)
    if scenarios is None:
        scenarios = [sc for sc in SCENARIOS if inapplicable(exp, sc) is None]
    rows, results = [], {}
    for sc in scenarios:
        for name in controllers:
            cfg = scenario_config(exp, sc, controller_table(exp, name))
            r = simulate(Experiment(cfg, exp.source))
            results[(sc, name)] = r
            row = {"scenario": sc, "controller": name, "status": r.status, "verdict": r.verdict,
                   "why": "; ".join(r.verdict_reasons)}
            row.update({k: r.metrics.get(k, math.nan) for k in KEYS})
            rows.append(row)
    return rows, results


def _header():
    return ["scenario", "controller", "status", "verdict"] + [("control_energy" if k == "u2_integral" else k) for k in KEYS]


def write_table(rows, out: Path) -> list[Path]:
    """Write the comparison's rows as metrics.csv and metrics.md.

    ``u2_integral`` is headed ``control_energy`` (the integral of u^2 dt).

    Parameters
    ----------
    rows : list of dict
        The rows of `compare`.
    out : Path
        The folder (created if absent).

    Returns
    -------
    list of Path
        The two files.
    """
    out.mkdir(parents=True, exist_ok=True)
    head = _header()
    keys = ["scenario", "controller", "status", "verdict"] + list(KEYS)
    p_csv = out / "metrics.csv"
    with p_csv.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(head)
        for r in rows:
            w.writerow([r[k] if isinstance(r[k], str) else f"{r[k]:.9g}" for k in keys])
    p_md = out / "metrics.md"
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        lines.append("| " + " | ".join(r[k] if isinstance(r[k], str) else f"{r[k]:.4g}" for k in keys) + " |")
    failed = [f"- {r['scenario']} / {r['controller']}: {r['why']}" for r in rows if r.get("verdict") == "fail" and r.get("why")]
    notes = ("\n\nstatus: ok = held (did not diverge); verdict: pass = held and met the experiment's [metrics] bounds."
             + ("\n\nFailed:\n" + "\n".join(failed) if failed else ""))
    p_md.write_text("\n".join(lines) + notes + "\n\ncontrol_energy: integral of u^2 dt (N^2 s); steady metrics over t >= steady_from.\n")
    return [p_csv, p_md]
