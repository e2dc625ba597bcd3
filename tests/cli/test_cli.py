"""The adaptfuzz command line."""

import json
import subprocess
import sys

import matplotlib.image as mpimg
import pytest

from adaptfuzz.cli import main

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_run_paper_writes_every_file(tmp_path, capsys):
    out = tmp_path / "paper"
    assert main(["run", "paper", "--out", str(out)]) == 0
    for name in ("fig6.png", "membership.png", "friction.png", "theta.png"):
        p = out / name
        assert p.read_bytes()[:8] == PNG_MAGIC, name
        img = mpimg.imread(p)
        assert img.shape[0] > 200 and img.shape[1] > 300, name
        assert img.std() > 0.01, f"{name} is blank"
    info = json.loads((out / "metrics.json").read_text())
    assert info["status"] == "ok"
    for k in ("rms_e1_steady", "max_abs_e1_steady", "max_abs_u", "tv_u", "iae", "ise", "itae", "settling_time"):
        assert isinstance(info["metrics"][k], float), k
    header = (out / "trajectory.csv").read_text().splitlines()[0]
    assert header.startswith("t,x1,x2,x1_ref,x2_ref,e1,e2,u")
    printed = capsys.readouterr().out
    assert "rms_e1_steady" in printed and "paper: ok" in printed


def test_run_with_set_and_bad_key(tmp_path, capsys):
    assert main(["run", "paper", "--out", str(tmp_path), "--no-figures", "--set", "simulation.t_end=6"]) == 0
    assert main(["run", "paper", "--out", str(tmp_path), "--set", "plant.mp=-1"]) == 2
    err = capsys.readouterr().err
    assert "adaptfuzz: error: paper.toml: plant.mp: must be > 0, got -1" in err
    assert "Traceback" not in err


def test_config_show_list_check(capsys):
    assert main(["config", "show", "paper"]) == 0
    text = capsys.readouterr().out
    assert "[controller]" in text and 'type = "adaptive-fuzzy"' in text
    assert main(["config", "list"]) == 0
    assert "paper" in capsys.readouterr().out
    assert main(["config", "check", "paper", "--set", "controller.gamma=10"]) == 0
    assert main(["config", "show", "nothing-here"]) == 2


@pytest.mark.parametrize("args", [[], ["compare"], ["run"], ["config"], ["config", "show"], ["config", "list"], ["config", "check"], ["study"], ["study", "gamma"]])
def test_help_everywhere(args):
    r = subprocess.run([sys.executable, "-m", "adaptfuzz", *args, "--help"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "usage: adaptfuzz" in r.stdout


def test_gamma_study(tmp_path):
    assert main(["study", "gamma", "--min", "1", "--max", "3000", "--points", "8", "--out", str(tmp_path), "--quiet",
                 "--set", "simulation.t_end=8"]) == 0
    info = json.loads((tmp_path / "gamma_sweep.json").read_text())
    assert info["gamma_min"] is not None and 1 < info["gamma_min"] <= 3000
    assert (tmp_path / "gamma_sweep.png").read_bytes()[:8] == PNG_MAGIC
    statuses = [r["status"] for r in info["rows"]]
    assert statuses[0] == "diverged" and statuses[-1] == "ok"


def test_unreadable_inputs_and_outputs_are_clean_errors(tmp_path, capsys):
    assert main(["run", str(tmp_path)]) == 2
    assert "is not a file" in capsys.readouterr().err
    bad = tmp_path / "bin.toml"
    bad.write_bytes(b"\xff\xfe[plant]")
    assert main(["run", str(bad)]) == 2
    assert "not UTF-8 text" in capsys.readouterr().err
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["run", "paper", "--out", str(blocker / "sub"), "--no-figures"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("adaptfuzz: error: ") and "Traceback" not in err


def test_compare_by_default_runs_the_scenarios_that_apply_and_names_those_it_skips(tmp_path, capsys):
    """The companion plant of theorem1 has no pole mass and no friction table: the default skips
    those two scenarios and says why; naming one of them is an error naming the plant."""
    out = tmp_path / "cmp"
    assert main(["compare", "theorem1", "--controllers", "pid", "--out", str(out), "--no-figures",
                 "--scenarios", "nominal,noise"]) == 0
    capsys.readouterr()
    from adaptfuzz.studies.compare import SCENARIOS, compare, inapplicable
    from adaptfuzz.config import Experiment

    exp = Experiment.load("theorem1").with_overrides({"simulation.t_end": 2.0, "metrics.steady_from": 1.0})
    assert [sc for sc in SCENARIOS if inapplicable(exp, sc)] == ["mass+50%", "friction-x3"]
    rows, _ = compare(exp, ["pid"])
    assert [r["scenario"] for r in rows] == ["nominal", "noise", "saturation"]
    assert main(["compare", "theorem1", "--controllers", "pid", "--out", str(out), "--no-figures",
                 "--scenarios", "mass+50%"]) == 2
    assert "scenario 'mass+50%' scales the pole mass mp" in capsys.readouterr().err
