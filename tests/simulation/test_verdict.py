"""The success verdict beside the stability status: "ok" says the run held, "pass" that it met the
experiment's [metrics] bounds; a swing-up whose pole hangs holds but fails."""

from __future__ import annotations

import math

import pytest

from adaptfuzz import simulate
from adaptfuzz.metrics import verdict
from adaptfuzz.studies.compare import compare


def test_packaged_runs_pass_their_own_bounds():
    r = simulate("paper")
    assert (r.status, r.verdict, r.verdict_reasons) == ("ok", "pass", [])
    assert r.experiment.built.criteria == {"rms_e1_steady": 0.01, "max_abs_e1_steady": 0.05}


def test_a_run_that_holds_can_fail_and_says_why():
    r = simulate("paper", metrics__max_rms_e1_steady=1e-4)
    assert r.status == "ok" and r.verdict == "fail"
    assert r.verdict_reasons == [f"rms_e1_steady = {r.metrics['rms_e1_steady']:.4g} > 0.0001 (metrics.max_rms_e1_steady)"]


def test_the_swing_up_with_a_pid_that_lets_the_pole_hang_fails():
    rows, _ = compare("swingup", ["pid", "swing-up"], ["mass+50%"])
    pid, swing = rows
    assert pid["status"] == "ok" and pid["rms_e1_steady"] > 1.0 and pid["verdict"] == "fail"
    assert "max_abs_e1_steady" in pid["why"]
    assert swing["verdict"] == "pass"


def test_verdict_rules():
    assert verdict("diverged", {}, {}, diverged_at=1.5, reason="state 0 is not finite") == \
        ("fail", ["diverged at t = 1.5 s: state 0 is not finite"])
    assert verdict("ok", {"rms_e1_steady": math.inf}, {"rms_e1_steady": 1.0}) == \
        ("fail", ["rms_e1_steady = inf is not finite (bound 1)"])
    assert verdict("ok", {"max_abs_u": 2.0}, {"max_abs_u": 2.0}) == ("pass", [])
    assert verdict("ok", {}, {}) == ("pass", [])


@pytest.mark.parametrize("name", ["paper", "swingup", "theorem1", "theorem1-order3", "wang"])
def test_every_packaged_experiment_that_holds_passes(name):
    assert simulate(name).verdict == "pass"
