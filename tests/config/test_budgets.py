"""Work is sized before it starts: runs whose logs or integration steps exceed a budget, rule
tables and sample grids over theirs are refused with the estimate and the way out; thinned logs
keep every k-th row. And each bad value found by hand ends in one line naming its key."""

from __future__ import annotations

import numpy as np
import pytest

from adaptfuzz import simulate
from adaptfuzz.config import Experiment
from adaptfuzz.config.budgets import MAX_LOG_BYTES, human, size
from adaptfuzz.errors import AdaptfuzzError, ConfigError


def test_long_run_is_refused_with_the_estimate_and_the_way_out():
    with pytest.raises(ConfigError) as exc:
        Experiment.load("paper").with_overrides({"simulation.t_end": 1e5})
    msg = str(exc.value)
    assert msg.startswith("paper.toml: simulation: the logs of this run would take 28.3 GiB (100,000,001 rows")
    assert "over the budget of 2 GiB" in msg and "simulation.log_every = 15" in msg and "ADAPTFUZZ_MAX_LOG_BYTES" in msg


def test_the_suggested_thinning_fits_and_metrics_come_from_the_logged_rows():
    exp = Experiment.load("paper").with_overrides({"simulation.t_end": 1e5, "simulation.log_every": 15,
                                                    "simulation.theta_every": 100})
    assert exp.built.log_bytes <= MAX_LOG_BYTES
    full = simulate("paper")
    thin = simulate("paper", simulation__log_every=10)
    assert len(thin.t) == 2001 and thin.t[-1] == 20.0
    np.testing.assert_array_equal(thin.x, full.x[::10])
    np.testing.assert_array_equal(thin.u, full.u[::10])
    np.testing.assert_array_equal(thin.theta, full.theta[::10])
    # metrics over every 10th sample: the RMS agrees to a few per cent, the peak may be missed
    assert thin.metrics["rms_e1_steady"] == pytest.approx(full.metrics["rms_e1_steady"], rel=0.05)
    assert thin.metrics["max_abs_u"] <= full.metrics["max_abs_u"]


def test_budget_from_key_and_environment(monkeypatch):
    with pytest.raises(ConfigError, match=r"simulation: the logs of this run would take .* over the budget of 1000 bytes"):
        Experiment.load("paper").with_overrides({"simulation.max_log_bytes": 1000})
    with pytest.raises(ConfigError, match="simulation.max_log_bytes: must be a positive size"):
        Experiment.load("paper").with_overrides({"simulation.max_log_bytes": "lots"})
    assert Experiment.load("paper").with_overrides({"simulation.t_end": 1e5, "simulation.max_log_bytes": "40 GiB"})
    monkeypatch.setenv("ADAPTFUZZ_MAX_LOG_BYTES", "1 MB")
    with pytest.raises(ConfigError, match="over the budget of 977 KiB"):
        Experiment.load("paper")
    monkeypatch.setenv("ADAPTFUZZ_MAX_LOG_BYTES", "-3")
    with pytest.raises(ConfigError, match="ADAPTFUZZ_MAX_LOG_BYTES: must be a positive size"):
        Experiment.load("paper")
    monkeypatch.delenv("ADAPTFUZZ_MAX_LOG_BYTES")
    monkeypatch.setenv("ADAPTFUZZ_MAX_STEPS", "1000")
    with pytest.raises(ConfigError, match=r"20,000 control periods x 1 substeps = 2e\+04 integration steps, over the budget"):
        Experiment.load("paper")


def test_rule_tables_are_sized_first(monkeypatch):
    with pytest.raises(ConfigError, match=r"controller.fuzzy.sets: 2000 x 2000 sets make 4e\+06 rules, over the budget of 1,000,000"):
        Experiment.load("paper").with_overrides({"controller.fuzzy.sets": 2000})
    # 1000 sets fit the rule budget, but Theta-hat logged at every row does not fit the log budget
    with pytest.raises(ConfigError, match=r"149 GiB .* 1000000 consequents"):
        Experiment.load("paper").with_overrides({"controller.fuzzy.sets": 1000})
    monkeypatch.setenv("ADAPTFUZZ_MAX_RULES", "10")
    with pytest.raises(ConfigError, match="5 x 5 sets make 25 rules, over the budget of 10"):
        Experiment.load("paper")


def test_sizes_and_their_words():
    assert size("4 GiB") == 4 * 2 ** 30 and size("500 MB") == 5e8 and size(4e9) == 4e9
    assert size(True) is None and size("-1") is None and size("4 parsecs") is None and size(float("nan")) is None
    assert human(2 * 2 ** 30) == "2 GiB" and human(12) == "12 bytes"


FINDINGS = [
    ({"controller.fuzzy.sets": -5}, "controller.fuzzy.sets: must be >= 2, got -5"),
    ({"initial.x0": [float("inf"), 0.0]}, "initial.x0[0]: must be finite, got inf"),
    ({"controller.theta0_scale": -0.01}, "controller.theta0_scale: must be >= 0 and finite"),
    ({"simulation.ts": 30.0}, "simulation.ts: the control period must not exceed t_end = 20, got 30"),
    ({"simulation.ts": 0.3}, "simulation.t_end: must be a whole number of control periods ts = 0.3"),
    ({"controller.fuzzy.breakpoints": [[-1, 0, 1], [-1, 0, 1]]}, "controller.fuzzy.breakpoints: conflicts with sets and spans"),
    ({"simulation.substeps": 1.5}, "simulation.substeps: must be an integer, got 1.5"),
    ({"simulation.log_every": 0}, "simulation.log_every: must be >= 1, got 0"),
    ({"actuator.delay": -1}, "actuator.delay: must be a non-negative integer below 2^64, got -1"),
    ({"controller.design.poles": [5.0, -5.0]}, "controller.design.poles: must all have negative real parts for A to be "
                                               "Hurwitz, got [5.0, -5.0]"),
    ({"controller.design.poles": [-1e308, -5.0]}, "controller.design.poles: are too large: the gains overflow"),
    ({"controller.type": []}, "controller.type: unknown type []"),
    ({"controller.theta0_scale": 1e308}, "controller.theta0_scale: must be at most 1e300"),
    ({"initial.x0": [4.0, 0.0]}, "initial.x0[0]: |x0[0]| = 4 is already beyond its divergence bound"),
    ({"name": "../../outside"}, "name: names the output folder, so it must be a plain folder name"),
    ({"name": "a/b"}, "name: names the output folder"),
    ({"name": 3}, "name: must be a non-empty string, got 3"),
    ({"metrics.max_abs_u": -1}, "metrics.max_abs_u: must be > 0, got -1"),
]


@pytest.mark.parametrize("overrides, message", FINDINGS)
def test_each_bad_value_found_by_hand_names_its_key(overrides, message):
    with pytest.raises(AdaptfuzzError) as exc:
        Experiment.load("paper").with_overrides(overrides)
    assert str(exc.value).startswith(f"paper.toml: {message}"), str(exc.value)
    assert "\n" not in str(exc.value)


def test_messages_of_the_python_api():
    from adaptfuzz import simulate_many

    with pytest.raises(ConfigError, match=r"give an experiment \(an Experiment, a packaged name or a TOML path\) or core objects"):
        simulate(None)
    with pytest.raises(ConfigError, match="an experiment is an Experiment, a packaged name or a TOML path, got None"):
        simulate_many([None])
    with pytest.raises(ConfigError, match="chunk: must be >= 1, got 0"):
        simulate_many(["paper"], chunk=0)
    with pytest.raises(ConfigError) as exc:
        Experiment.load("paper").with_overrides({"controller.design.q[9]": 1})
    assert "--set" not in str(exc.value)
    with pytest.raises(ConfigError, match="overrides are a dict of dotted keys"):
        Experiment.load("paper").with_overrides("controller.gamma=1")
    from adaptfuzz.errors import ParameterError

    assert str(ParameterError("x0: element 0 must be finite, got inf", "x0", "element 0 must be finite, got inf")) == \
        "x0: element 0 must be finite, got inf"
