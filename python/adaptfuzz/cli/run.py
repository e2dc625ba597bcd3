"""``adaptfuzz run``: one experiment; metrics.json, the trajectory (trajectory.csv, or
trajectory.npz when large) and its figures."""

from __future__ import annotations

import contextlib
import json
import math
import time
from pathlib import Path

import numpy as np

from ..config.paths import folder
from ..errors import ConfigError
from ..metrics import KEYS, units
from ..plotting.parallel import FigureProcesses
from .common import add_out, add_set, experiment_of, name_of, output_folder, source_of

__all__ = ["write_outputs", "write_csv", "print_metrics", "metric_units", "add_parser"]


def _json_value(v):
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def metric_units(result) -> dict[str, str]:
    """The unit of each metric of ``result`` (`adaptfuzz.metrics.units`), from its plant's units of
    the tracked states and of the input ("" where the plant does not know them)."""
    b = result.experiment.built.plant if result.experiment is not None else None
    if b is None:
        return units()
    return units([b.state_units[i] for i in b.tracked], b.input_unit)


#: Above this many values the trajectory is written as trajectory.npz (numpy's savez, about 8 bytes
#: a value) rather than trajectory.csv (about 16 bytes a value as text).
CSV_MAX_VALUES = 2_000_000


def write_outputs(result, out: Path, figures: bool = True, trajectory: str = "auto",
                  drawing: FigureProcesses | None = None) -> list[Path]:
    """metrics.json, the trajectory and the figures of a run into ``out``. ``trajectory``: "csv",
    "npz" (numpy savez, one named array per column), "none", or "auto" (CSV up to
    CSV_MAX_VALUES values, npz beyond). ``drawing``: started figure processes, which draw the
    figures while the other files are written (without them, the figures are drawn here)."""
    if trajectory not in ("auto", "csv", "npz", "none"):
        raise ConfigError("--trajectory", f"must be auto, csv, npz or none, got {trajectory!r}")
    folder(out, "--out")
    if figures and drawing is not None:
        drawing.submit(result, out)
    written = []
    info = {
        "experiment": result.experiment.name if result.experiment else None,
        "source": result.experiment.source if result.experiment else None,
        "status": result.status,
        "verdict": result.verdict,
        "verdict_reasons": result.verdict_reasons,
        "diverged_at": result.diverged_at,
        "reason": result.reason,
        "metrics": {k: _json_value(v) for k, v in result.metrics.items()},
        "design": {k: np.asarray(v).tolist() for k, v in result.meta.items() if k in ("gains", "P", "Q", "e1_weights")},
        "units": metric_units(result),
    }
    p = out / "metrics.json"
    p.write_text(json.dumps(info, indent=2) + "\n")
    written.append(p)
    n = result.e.shape[1]
    cols = [result.t[:, None], result.x, result.x_ref, result.e, result.u[:, None], result.u_cmd[:, None], result.E1[:, None]]
    header = (["t"] + [f"x{i + 1}" for i in range(result.x.shape[1])] + [f"x{i + 1}_ref" for i in range(n)]
              + [f"e{i + 1}" for i in range(n)] + ["u", "u_cmd", "E1"])
    values = len(result.t) * len(header)
    kind = ("csv" if values <= CSV_MAX_VALUES else "npz") if trajectory == "auto" else trajectory
    if kind == "csv":
        p = out / "trajectory.csv"
        write_csv(p, np.hstack(cols), header)
        written.append(p)
    elif kind == "npz":
        p = out / "trajectory.npz"
        data = np.hstack(cols)
        np.savez(p, **{h: data[:, j] for j, h in enumerate(header)})
        written.append(p)
    if figures and drawing is not None:
        written += drawing.wait()
    elif figures:
        from ..plotting.experiment import write_run

        written += write_run(result, out)
    return written


def write_csv(path: Path, data: np.ndarray, header: list[str], rows: int = 4096) -> None:
    """``np.savetxt(path, data, delimiter=",", header=",".join(header), comments="", fmt="%.9g")``,
    byte for byte, formatting ``rows`` rows with one ``%`` rather than one a row (faster by half)."""
    n, m = data.shape
    line = ",".join(["%.9g"] * m) + "\n"
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for i in range(0, n, rows):
            block = data[i:i + rows]
            f.write((line * block.shape[0]) % tuple(block.ravel().tolist()))


def print_metrics(result) -> None:
    name = result.experiment.name if result.experiment else "run"
    status = result.status if result.ok else f"{result.status} at t = {result.diverged_at:.4f} s ({result.reason})"
    why = f" ({'; '.join(result.verdict_reasons)})" if result.verdict_reasons and result.ok else ""
    print(f"{name}: {status}, verdict {result.verdict}{why}")
    unit = metric_units(result)
    for k in KEYS:
        v = result.metrics.get(k)
        if v is not None:
            print(f"  {k:<20} {v:.6g} {unit.get(k, '') if unit.get(k) != '1' else ''}".rstrip())


def cmd_run(args) -> int:
    # the figure processes start first (`adaptfuzz.cli.main` starts them before the command is even
    # imported): they import matplotlib while the experiment loads and runs
    drawing = getattr(args, "figure_processes", None)
    if drawing is not None and args.no_figures:   # "--no-fig", abbreviated: not foreseen
        drawing.close()
        drawing = None
    if drawing is None and not args.no_figures:
        drawing = FigureProcesses()
    with drawing if drawing is not None else contextlib.nullcontext():
        from ..simulation import simulate

        exp = experiment_of(args)
        t0 = time.perf_counter()
        result = simulate(exp)
        t_sim = time.perf_counter() - t0
        out = output_folder(args, name_of(args.experiment), "run", source_of(args.experiment))
        files = write_outputs(result, out, figures=not args.no_figures, trajectory=args.trajectory, drawing=drawing)
    print_metrics(result)
    if exp.config.get("compare"):
        from ..reports import theta_norms
        from ..studies.variants import write_variants

        written, rows = write_variants(exp, out, figure=None if args.no_figures else theta_norms)
        files += written
        for row in rows:
            rms = "lost" if row["rms_e1_steady"] is None else f"{row['rms_e1_steady']:.3e}"
            print(f"  {row['label']:<36} {row['status']:<9} {row.get('verdict', ''):<5} steady RMS |e1| {rms:<10} max ||theta|| {row['max_theta_norm']:.4g}")
    print(f"simulated {result.t[-1]:.3g} s of plant time in {t_sim * 1e3:.1f} ms; wrote {len(files)} files to {out}/")
    for f in files:
        print(f"  {f}")
    return 0 if result.passed or not args.strict else 1


def add_parser(sub) -> None:
    r = sub.add_parser("run", help="run an experiment and write figures and metrics",
                       description="Run a packaged experiment (e.g. paper) or a TOML file and write into OUT: "
                                   "metrics.json (metrics, verdict, design, units), trajectory.csv (or .npz), fig6.png, "
                                   "membership.png (grid fuzzy systems), friction.png (plants with friction), theta.png "
                                   "(adaptive controllers), lyapunov.png (V(t) and its rises), frames.png (a cart-pole), "
                                   "estimates.png and excitation.png where the controller logs them, and compare.json and theta_norms.png for an "
                                   "experiment with a [compare] table.")
    r.add_argument("experiment", nargs="?", default="paper", help="packaged name or TOML path (default: paper)")
    add_out(r, "runs/NAME")
    add_set(r)
    r.add_argument("--no-figures", action="store_true", help="write metrics and trajectory only")
    r.add_argument("--trajectory", choices=["auto", "csv", "npz", "none"], default="auto",
                   help="trajectory file: csv, npz (numpy savez), none, or auto (default): csv up to "
                        f"{CSV_MAX_VALUES:,} values, npz beyond")
    r.add_argument("--strict", action="store_true", help="exit with status 1 when the run diverges or fails its "
                                                          "[metrics] success criteria")
    r.set_defaults(func=cmd_run)
