"""What a run writes and where: the trajectory as CSV for small runs, npz beyond (or as asked, or
none), the verdict in metrics.json, nothing outside the output folder whatever the name."""

from __future__ import annotations

import json

import numpy as np

from adaptfuzz.cli.common import MARKER
from adaptfuzz.cli import main
from adaptfuzz.cli.run import CSV_MAX_VALUES


def test_small_runs_write_csv_and_large_ones_npz(tmp_path, capsys):
    assert main(["run", "paper", "--no-figures", "--out", str(tmp_path / "a")]) == 0
    assert (tmp_path / "a" / "trajectory.csv").is_file() and not (tmp_path / "a" / "trajectory.npz").exists()
    info = json.loads((tmp_path / "a" / "metrics.json").read_text())
    assert info["status"] == "ok" and info["verdict"] == "pass" and info["verdict_reasons"] == []
    # 20,001 rows are under the CSV limit; 200 s are not
    assert 20001 * 10 <= CSV_MAX_VALUES < 200001 * 10   # 10 columns: t, x1, x2, x1_ref, x2_ref, e1, e2, u, u_cmd, E1
    assert main(["run", "paper", "--no-figures", "--out", str(tmp_path / "b"), "--set", "simulation.t_end=200"]) == 0
    z = np.load(tmp_path / "b" / "trajectory.npz")
    assert not (tmp_path / "b" / "trajectory.csv").exists()
    assert list(z.keys())[:3] == ["t", "x1", "x2"] and z["t"].shape == (200001,) and z["t"][-1] == 200.0
    assert main(["run", "paper", "--no-figures", "--out", str(tmp_path / "c"), "--trajectory", "none"]) == 0
    assert sorted(p.name for p in (tmp_path / "c").iterdir()) == [MARKER, "metrics.json"]
    assert main(["run", "paper", "--no-figures", "--out", str(tmp_path / "d"), "--trajectory", "npz"]) == 0
    np.testing.assert_allclose(np.load(tmp_path / "d" / "trajectory.npz")["e1"],
                               np.loadtxt(tmp_path / "a" / "trajectory.csv", delimiter=",", skiprows=1)[:, 5], rtol=1e-8)
    out = capsys.readouterr().out
    assert "paper: ok, verdict pass" in out


def test_strict_exits_1_on_a_failed_verdict(tmp_path, capsys):
    args = ["run", "paper", "--no-figures", "--trajectory", "none", "--out", str(tmp_path), "--strict"]
    assert main(args) == 0
    assert main([*args, "--set", "metrics.max_rms_e1_steady=1e-5"]) == 1
    assert "verdict fail (rms_e1_steady = 0.0008163 > 1e-05 (metrics.max_rms_e1_steady))" in capsys.readouterr().out


def test_a_name_cannot_lead_outside_the_output_folder(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "work").mkdir()
    monkeypatch.chdir(tmp_path / "work")
    for name in ("../../escaped", "/tmp/escaped", "a/b", "..", ".hidden"):
        assert main(["run", "paper", "--no-figures", "--set", f"name={json.dumps(name)}"]) == 2
        assert "name: names the output folder, so it must be a plain folder name" in capsys.readouterr().err
    study = tmp_path / "study.toml"
    study.write_text('name = "../../escaped"\n[montecarlo]\nexperiment = "paper"\nruns = 2\n[montecarlo.vary]\n'
                     '"plant.mp" = { uniform = [0.05, 0.15] }\n')
    assert main(["montecarlo", str(study), "--quiet", "--no-figures"]) == 2
    assert "name: names the output folder" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["study.toml", "work"]
    assert list((tmp_path / "work").iterdir()) == []
