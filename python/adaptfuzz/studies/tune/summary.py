"""A tuning study's summaries: what summary.json holds (the start's, the tuned candidate's and the
reference's assessments on the training scenarios, the held-out metrics) and the before/after table."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from .evaluate import succeeded
from .study import Tune, aggregate

if TYPE_CHECKING:
    from .search import TuneResult

__all__: list[str] = []


def _clean(v):
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_clean(x) for x in v]
    return v


def _view(tn: Tune, a: dict) -> dict:
    return {"objective": a["objective"], "constraints": {f"{c.aggregate} {c.metric}": v for c, v in zip(tn.constraints, a["constraints"])},
            "violation": a["violation"], "feasible": a["feasible"], "success_rate": a["success_rate"], "held": a["held"]}


def held_metrics(tn: Tune, rows: list[dict]) -> dict:
    """What the before/after table shows of a configuration on a set of scenarios."""
    a = {t.label: t.of(rows) for t in tn.objective}
    return {**a, "worst max_abs_u": aggregate([r["max_abs_u"] for r in rows], "worst"),
            "success_rate": sum(succeeded(tn, r) for r in rows) / len(rows),
            "held": sum(r["status"] == "ok" for r in rows) / len(rows)}


def summary(res: TuneResult) -> dict:
    tn = res.tune
    out = {"name": tn.name, "seed": tn.seed, "budget": tn.budget, "evaluations": res.evaluations, "generations": res.generations,
           "restarts": max([c["restart"] for c in res.candidates] + [0]),
           "parameters": {p.key: p.spec() for p in tn.parameters},
           "objective": " + ".join((f"{t.weight:g} x " if t.weight != 1 else "") + t.label for t in tn.objective),
           "scenarios": {"nominal": tn.nominal, "training": tn.training, "held_out": tn.held_out,
                         "vary": tn.scenarios.spec()["vary"] if tn.scenarios else {}, "seed": tn.scenarios.seed if tn.scenarios else None},
           "start": {"params": res.start["params"], "training": _view(tn, _assessment(res.start))},
           "tuned": {"params": res.best["params"], "candidate": res.best.get("id"), "generation": res.best["generation"],
                     "evaluations": res.best["evaluations"], "training": _view(tn, _assessment(res.best))}}
    if res.reference is not None:
        out["reference"] = {"source": tn.reference.source, "training": _view(tn, _assessment(res.reference))}
    if res.held_out:
        out["held_out"] = {k: held_metrics(tn, v["rows"]) for k, v in res.held_out.items()}
    return _clean(out)


def _assessment(c: dict) -> dict:
    if "assessment" in c:
        return c["assessment"]
    return {"objective": c["objective"], "constraints": [], "violation": c["violation"], "feasible": c["feasible"],
            "success_rate": c["success_rate"], "held": math.nan}


def heldout_table(res: TuneResult) -> str:
    """The before/after table on the held-out scenarios (markdown)."""
    tn = res.tune
    names = [k for k in ("start", "tuned", "reference") if k in res.held_out]
    cols = {k: held_metrics(tn, res.held_out[k]["rows"]) for k in names}
    heads = list(cols[names[0]])
    label = {"start": "start", "tuned": "tuned", "reference": f"reference ({tn.reference.name if tn.reference else ''})"}
    lines = [f"Held-out scenarios: {tn.held_out} draws (indices {tn.training} .. {tn.training + tn.held_out - 1}"
             f" of the scenario study, seed {tn.scenarios.seed if tn.scenarios else '-'})", "",
             "| configuration | " + " | ".join(heads) + " |", "|---" * (len(heads) + 1) + "|"]
    for k in names:
        cells = []
        for h in heads:
            v = cols[k][h]
            cells.append(f"{100 * v:.1f} %" if h in ("success_rate", "held") else f"{v:.4g}")
        lines.append(f"| {label[k]} | " + " | ".join(cells) + " |")
    lines += ["", "| parameter | start | tuned |", "|---|---|---|"]
    for p in tn.parameters:
        lines.append(f"| {p.key} | {p.start:.6g} | {res.best['params'][p.key]:.6g} |")
    return "\n".join(lines) + "\n"
