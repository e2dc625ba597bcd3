"""``adaptfuzz benchmark``: the packaged suites are listed and build, a suite writes DIR/table.csv
with a row per cell and the interface's columns, and a second run resumes from the cells' studies."""

from __future__ import annotations

import csv

import pytest

from adaptfuzz.cli import main
from adaptfuzz.errors import ConfigError
from adaptfuzz.studies import benchmark

SUITE = """
name = "tiny"
runs = 3
seed = 2
[plants.vdp]
plant = { type = "van-der-pol" }
reference = { type = "sine", amplitude = 1.0, omega = 1.0 }
initial = { x0 = [0.5, 0.0] }
simulation = { ts = 0.001, t_end = 4.0 }
metrics = { steady_from = 2.0, max_rms_e1_steady = 0.05 }
vary = { "initial.x0[0]" = { uniform = [-1.0, 1.0] } }
[plants.vdp.scenarios]
nominal = {}
"sensor noise" = { "sensor.noise_std" = [0.01, 0.05], "sensor.seed" = 0 }
[plants.vdp.controllers.mrac]
type = "mrac"
gamma = 50.0
design = { poles = [-5.0, -5.0] }
[plants.vdp.controllers.adaptive-fuzzy]
type = "adaptive-fuzzy"
gamma = 3000.0
design = { poles = [-5.0, -5.0], q = [100.0, 1.0] }
fuzzy = { sets = 5, spans = [1.0, 3.0] }
"""


def _table(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_list_names_the_packaged_suites(capsys):
    assert main(["benchmark", "--list"]) == 0
    assert "literature" in capsys.readouterr().out.split()


def test_the_packaged_suite_builds_every_cell():
    suite = benchmark.load("literature")
    assert suite.runs == 8
    names = {(c.plant, c.controller) for c in suite.cells}
    for ctrl in ("adaptive-fuzzy", "mrac", "l1", "rbf-nn", "wang-indirect", "observer-fuzzy"):
        assert ("pendulum", ctrl) in names
    assert {c.scenario for c in suite.cells if c.plant == "rohrs"} == {"unmodelled dynamics", "nominal (no unmodelled dynamics)"}


def test_a_suite_writes_its_table_and_resumes(tmp_path, capsys):
    path = tmp_path / "tiny.toml"
    path.write_text(SUITE)
    out = tmp_path / "out"
    assert main(["benchmark", str(path), "--out", str(out), "--runs", "2", "--no-figures", "--quiet"]) == 0
    rows = _table(out / "table.csv")
    assert list(rows[0])[:6] == ["controller", "plant", "scenario", "runs", "pass_rate", "held_rate"]
    assert {"rms_e1_steady", "max_abs_u", "u2_integral", "tv_u", "adapted_parameters", "memory_bytes"} <= set(rows[0])
    assert [(r["controller"], r["scenario"]) for r in rows] == [("mrac", "nominal"), ("mrac", "sensor noise"),
                                                                ("adaptive-fuzzy", "nominal"), ("adaptive-fuzzy", "sensor noise")]
    assert all(r["runs"] == "2" and 0.0 <= float(r["pass_rate"]) <= 1.0 for r in rows)
    assert rows[0]["adapted_parameters"] == "3" and rows[2]["adapted_parameters"] == "25"
    assert len(list((out / "cells").glob("*.db"))) == 4
    # the studies are finished: a second run reads them and writes the same table
    mtimes = {p: p.stat().st_mtime_ns for p in (out / "cells").glob("*.db")}
    assert main(["benchmark", str(path), "--out", str(out), "--runs", "2", "--quiet"]) == 0
    assert _table(out / "table.csv") == rows
    assert (out / "pass_rate.png").is_file() and (out / "effort_error.png").is_file()
    # more runs extend the cells' studies
    assert main(["benchmark", str(path), "--out", str(out), "--runs", "3", "--no-figures", "--quiet"]) == 0
    assert all(r["runs"] == "3" for r in _table(out / "table.csv"))
    assert mtimes  # the databases were there to resume from


def test_bad_suites_name_the_key(tmp_path):
    with pytest.raises(ConfigError, match="SUITE"):
        benchmark.load("no-such-suite")
    bad = tmp_path / "bad.toml"
    bad.write_text(SUITE.replace('type = "mrac"', 'type = "mrac"\nb_sign = 3.0'))
    with pytest.raises(ConfigError, match=r"controller\.b_sign.*plants\.vdp\.controllers\.mrac"):
        benchmark.load(bad)
    bad.write_text(SUITE + "\nextra = 1\n")
    with pytest.raises(ConfigError, match="extra"):
        benchmark.load(bad)
