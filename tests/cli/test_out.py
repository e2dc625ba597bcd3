"""One default output folder, runs/NAME, and no command overwriting another experiment's outputs."""

import json
import os

import pytest

from adaptfuzz.cli import main
from adaptfuzz.cli.common import MARKER, name_of

FAST = ["--set", "simulation.t_end=1", "--set", "metrics.steady_from=0.5"]


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _own_copy(workdir, capsys, stem="mine"):
    assert main(["config", "show", "paper"]) == 0
    p = workdir / f"{stem}.toml"
    p.write_text(capsys.readouterr().out)
    assert 'name = "paper"' in p.read_text()          # the copy keeps the packaged name
    return p


def test_name_is_the_stem_of_a_file_and_the_packaged_name_otherwise(tmp_path):
    assert name_of("paper") == "paper" and name_of("paper-montecarlo") == "paper-montecarlo"
    assert name_of(tmp_path / "sub" / "my.run.toml") == "my.run" and name_of("paper.toml") == "paper"


def test_a_copy_of_paper_runs_into_its_own_folder(workdir, capsys):
    mine = _own_copy(workdir, capsys)
    assert main(["run", "paper", "--no-figures", *FAST]) == 0
    before = (workdir / "runs" / "paper" / "metrics.json").read_bytes()
    assert main(["run", str(mine), "--no-figures", *FAST, "--set", "controller.gamma=500"]) == 0
    assert (workdir / "runs" / "mine" / "metrics.json").is_file()
    assert (workdir / "runs" / "paper" / "metrics.json").read_bytes() == before
    marker = json.loads((workdir / "runs" / "mine" / MARKER).read_text())
    assert marker == {"command": "run", "source": str(mine.resolve())}


def test_another_experiments_folder_is_refused_without_force(workdir, capsys):
    mine = _own_copy(workdir, capsys)
    assert main(["run", "paper", "--no-figures", *FAST]) == 0
    paper = workdir / "runs" / "paper" / "metrics.json"
    before = paper.read_bytes()
    capsys.readouterr()
    assert main(["run", str(mine), "--out", "runs/paper", "--no-figures", *FAST, "--set", "controller.gamma=500"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("adaptfuzz: error: --out: runs/paper holds the outputs of `run` of packaged:paper") and "--force" in err
    assert paper.read_bytes() == before
    # the same experiment again (other --set values) writes there; --force takes another's folder
    assert main(["run", "paper", "--no-figures", *FAST, "--set", "controller.gamma=800"]) == 0
    assert main(["run", str(mine), "--out", "runs/paper", "--force", "--no-figures", *FAST]) == 0
    assert json.loads((workdir / "runs" / "paper" / MARKER).read_text())["source"] == str(mine.resolve())


def test_another_command_is_refused_and_an_unreadable_marker_too(workdir, capsys):
    assert main(["run", "paper", "--no-figures", *FAST]) == 0
    capsys.readouterr()
    assert main(["export", "c", "paper", "--out", "runs/paper"]) == 2
    assert "holds the outputs of `run` of packaged:paper, not of `export c`" in capsys.readouterr().err
    (workdir / "runs" / "paper" / MARKER).write_bytes(b"\xff")
    assert main(["run", "paper", "--no-figures", *FAST]) == 2
    assert f"an unreadable {MARKER}" in capsys.readouterr().err


def test_every_folder_command_defaults_to_runs_name(workdir, capsys):
    mine = _own_copy(workdir, capsys)
    assert main(["export", "c", "paper-encoder"]) == 0
    assert sorted(p.name for p in (workdir / "runs" / "paper-encoder-c").iterdir()) == \
        sorted([MARKER, "paper_encoder.h", "paper_encoder.c"])
    assert main(["export", "c", str(mine), "--prefix", "pend"]) == 0
    assert (workdir / "runs" / "mine-c" / "pend.h").is_file()
    assert main(["study", "gamma", str(mine), "--points", "2", "--min", "100", "--max", "3000", "--quiet", *FAST]) == 0
    assert (workdir / "runs" / "mine-gamma" / "gamma_sweep.csv").is_file()
    assert main(["compare", "paper", "--controllers", "pid", "--scenarios", "nominal", "--no-figures", *FAST]) == 0
    assert (workdir / "runs" / "paper-compare" / "metrics.md").is_file()


def test_montecarlo_of_an_own_file_is_named_after_the_file_and_the_study(workdir, capsys):
    mine = _own_copy(workdir, capsys)
    common = ["--runs", "4", "--quiet", "--no-figures", *FAST]
    assert main(["montecarlo", str(mine), "--study", "paper-montecarlo", *common]) == 0
    assert (workdir / "runs" / "mine-paper-montecarlo" / "montecarlo.db").is_file()
    assert capsys.readouterr().out.startswith("mine-paper-montecarlo: 4 runs")
    # the packaged study afterwards: its own folder, not refused
    assert main(["montecarlo", "paper-montecarlo", *common]) == 0
    assert capsys.readouterr().out.startswith("paper-montecarlo: 4 runs")
    assert sorted(os.listdir(workdir / "runs")) == ["mine-paper-montecarlo", "paper-montecarlo"]


@pytest.mark.parametrize("width", [60, 80, 120])
def test_the_compare_table_fits_the_terminal_and_names_its_units(width):
    from adaptfuzz import Experiment
    from adaptfuzz.cli.compare import terminal_table
    from adaptfuzz.metrics import KEYS

    rows = [{"scenario": sc, "controller": c, "status": st, "verdict": "pass" if st == "ok" else "fail",
             **{k: (0.000123456 * (i + 1) if st == "ok" else float("inf")) for i, k in enumerate(KEYS)}}
            for sc in ("nominal", "friction-x3") for c in ("adaptive-fuzzy", "feedback-linearization")
            for st in ("ok", "diverged")]
    text = terminal_table(rows, Experiment.load("paper"), width=width)
    lines = text.splitlines()
    assert all(len(line) <= width for line in lines[:-1]), text
    assert "[rad]" in lines[1] and len(lines) == 2 + len(rows) + 1
    if width >= 120:
        assert "[N]" in lines[1] and "[s]" in lines[1]


def test_metrics_json_gives_every_metric_its_unit(workdir):
    assert main(["run", "paper", "--no-figures", *FAST]) == 0
    info = json.loads((workdir / "runs" / "paper" / "metrics.json").read_text())
    assert set(info["units"]) == set(info["metrics"])
    assert info["units"]["rms_e1_steady"] == "rad" and info["units"]["max_abs_u"] == "N"
    assert info["units"]["settling_time"] == "s" and info["units"]["chatter_u"] == "1"


def test_config_list_names_the_packaged_studies(capsys):
    from adaptfuzz.studies.montecarlo import packaged_studies

    assert main(["config", "list"]) == 0
    out = capsys.readouterr().out
    assert "paper" in out and packaged_studies() and all(name in out for name in packaged_studies())
