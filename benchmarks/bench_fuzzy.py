"""adaptfuzz's fuzzy systems against scikit-fuzzy, simpful and pyfuzzylite, side by side.

The paper's 2-input, 25-rule system (Fig. 5 sets, Table 1 rules) in two forms:
  ts      zero-order Takagi-Sugeno: triangles, product AND, weighted average of constants
          (adaptfuzz GridFls, adaptfuzz FuzzySystem, pyfuzzylite, simpful)
  mamdani min AND, min implication, max aggregation, centroid (adaptfuzz FuzzySystem and
          pyfuzzylite at resolution 100, scikit-fuzzy on a 101-point universe, simpful with its
          default 1000 subdivisions)
Times: one evaluation (median of repeated single calls) and batch (rows per second). Outputs
are compared with adaptfuzz's on the same rows (max |difference|).

The peers' numpy pins differ from ours, so they run in a separate interpreter:
    python3 -m venv /tmp/fuzzpeers
    /tmp/fuzzpeers/bin/pip install scikit-fuzzy==0.5.0 simpful==2.12.0 pyfuzzylite==8.0.6 scipy networkx packaging
    python3 benchmarks/bench_fuzzy.py --peers-python /tmp/fuzzpeers/bin/python

With --fll, the Mamdani engines of .fll files against fuzzylite 6 C++ and pyfuzzylite 8, on one core:
SimpleDimmer and MATLAB's tipper (from ADAPTFUZZ_CONFORMANCE) and the 25-rule Mamdani above. A small
C++ driver (benchmarks/fuzzylite/time_fll.cpp, compiled here against Debian's fuzzylite 6:
`apt-get install -y libfuzzylite-dev fuzzylite`) times engine->process() per row; adaptfuzz evaluates
the same rows on one thread (RAYON_NUM_THREADS=1); pyfuzzylite its vectorised process() over them.
The three run interleaved, round after round, and the medians are compared:
    ADAPTFUZZ_CONFORMANCE=../shared/conformance python3 benchmarks/bench_fuzzy.py --fll \
        --peers-python /tmp/fuzzpeers/bin/python

With --engines, every .fll engine of ADAPTFUZZ_CONFORMANCE and of tests/data/pyfuzzylite8 that both
load, adaptfuzz's evaluate(X) on one thread against pyfuzzylite 8's vectorised process() in this
interpreter (the `bench` extra), interleaved round after round, medians per row and their ratio; and
exact defuzzification (resolution "exact") against the files' sampled one on the engines it applies to:
    ADAPTFUZZ_CONFORMANCE=../shared/conformance python3 benchmarks/bench_fuzzy.py --engines
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

LABELS = ["NL", "NS", "Z", "PS", "PL"]
TABLE1 = {"PL": "Z PL PL PL PL", "PS": "NL Z PS PL PL", "Z": "NL NS Z PS PL", "NS": "NL NL NS Z PL", "NL": "NL NL NL NL Z"}
SPANS = {"e1": 0.5, "e2": 2.0}


def breakpoints(span):
    return [-span + span * 0.5 * i for i in range(5)]


def tri(span, i):
    b = breakpoints(span)
    return b[max(i - 1, 0)], b[i], b[min(i + 1, 4)]


def out_tri(i):
    c = (i - 2) * 5.0
    return max(c - 5.0, -10.0), c, min(c + 5.0, 10.0)


def rules():
    for row, cells in TABLE1.items():
        for col, cell in zip(LABELS, cells.split()):
            yield col, row, cell


def fll(kind: str) -> str:
    lines = ["Engine: paper"]
    for name, span in SPANS.items():
        lines += [f"InputVariable: {name}", "  enabled: true", f"  range: {-span} {span}", "  lock-range: true"]
        lines += [f"  term: {LABELS[i]} Triangle {' '.join(map(str, tri(span, i)))}" for i in range(5)]
    lines += ["OutputVariable: u", "  enabled: true", "  range: -10 10", "  lock-range: false"]
    if kind == "ts":
        lines += ["  aggregation: none", "  defuzzifier: WeightedAverage TakagiSugeno", "  default: nan", "  lock-previous: false"]
        lines += [f"  term: {LABELS[i]} Constant {(i - 2) * 5.0}" for i in range(5)]
        ops = ["  conjunction: AlgebraicProduct", "  disjunction: none", "  implication: none"]
    else:
        lines += ["  aggregation: Maximum", "  defuzzifier: Centroid 100", "  default: nan", "  lock-previous: false"]
        lines += [f"  term: {LABELS[i]} Triangle {' '.join(map(str, out_tri(i)))}" for i in range(5)]
        ops = ["  conjunction: Minimum", "  disjunction: Maximum", "  implication: Minimum"]
    lines += ["RuleBlock: rules", "  enabled: true"] + ops + ["  activation: General"]
    lines += [f"  rule: if e1 is {c} and e2 is {r} then u is {o}" for c, r, o in rules()]
    return "\n".join(lines) + "\n"


def rows(n, seed=1):
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(-0.5, 0.5, n), rng.uniform(-2.0, 2.0, n)])


def timed_single(fn, X, budget=1.0, max_calls=200_000):
    """Median over batches of single calls of fn(x) for x in X (seconds per call)."""
    k = len(X)
    per = []
    calls = 0
    start = time.perf_counter()
    while time.perf_counter() - start < budget and calls < max_calls:
        t0 = time.perf_counter()
        for i in range(min(k, 200)):
            fn(X[(calls + i) % k])
        per.append((time.perf_counter() - t0) / min(k, 200))
        calls += min(k, 200)
    return float(np.median(per))


def timed_batch(fn, X, repeats=3):
    best = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(X)
        best.append(time.perf_counter() - t0)
    return float(np.median(best)), len(X)


# ---------------------------------------------------------------- peers (separate interpreter)

def peers(n_compare, n_batch):
    out = {}
    X = rows(n_compare)
    Xb = rows(n_batch, seed=2)
    import fuzzylite as fl
    for kind in ("ts", "mamdani"):
        e = fl.FllImporter().from_string(fll(kind))
        a, b, u = e.input_variable(0), e.input_variable(1), e.output_variable(0)

        def one(x, e=e, a=a, b=b, u=u):
            a.value, b.value = x[0], x[1]
            e.process()
            return float(np.asarray(u.value).ravel()[0])

        def batch(M, e=e):
            e.input_values = M
            e.process()
            return np.asarray(e.output_values)[:, 0]

        single = timed_single(one, X, budget=1.0)
        bt, bn = timed_batch(batch, Xb)
        out[f"pyfuzzylite/{kind}"] = {"single": single, "batch_rows_per_s": bn / bt, "y": [one(x) for x in X]}
    import simpful as sf
    for kind in ("ts", "mamdani"):
        FS = sf.FuzzySystem(operators=["AND_PRODUCT"] if kind == "ts" else None, show_banner=False, verbose=False)
        for name, span in SPANS.items():
            sets = []
            for i in range(5):
                p, q, r = tri(span, i)
                pts = [[p, 1.0 if p == q else 0.0], [q, 1.0], [r, 1.0 if r == q else 0.0]]
                pts = [pt for j, pt in enumerate(pts) if j == 0 or pt[0] != pts[j - 1][0]]
                sets.append(sf.FuzzySet(points=pts, term=LABELS[i]))
            FS.add_linguistic_variable(name, sf.LinguisticVariable(sets, universe_of_discourse=[-span, span]))
        if kind == "ts":
            for i in range(5):
                FS.set_crisp_output_value(LABELS[i], (i - 2) * 5.0)
        else:
            sets = []
            for i in range(5):
                p, q, r = out_tri(i)
                pts = [[p, 1.0 if p == q else 0.0], [q, 1.0], [r, 1.0 if r == q else 0.0]]
                pts = [pt for j, pt in enumerate(pts) if j == 0 or pt[0] != pts[j - 1][0]]
                sets.append(sf.FuzzySet(points=pts, term=LABELS[i]))
            FS.add_linguistic_variable("u", sf.LinguisticVariable(sets, universe_of_discourse=[-10, 10]))
        FS.add_rules([f"IF (e1 IS {c}) AND (e2 IS {r}) THEN (u IS {o})" for c, r, o in rules()])

        def one(x, FS=FS, kind=kind):
            FS.set_variable("e1", float(x[0]), verbose=False)
            FS.set_variable("e2", float(x[1]), verbose=False)
            r = FS.Sugeno_inference(["u"]) if kind == "ts" else FS.Mamdani_inference(["u"])
            return float(r["u"])

        single = timed_single(one, X, budget=1.0, max_calls=5000)
        out[f"simpful/{kind}"] = {"single": single, "batch_rows_per_s": 1.0 / single, "y": [one(x) for x in X]}
    import skfuzzy as fuzz
    import skfuzzy.control as ctrl
    ants = {}
    for name, span in SPANS.items():
        v = ctrl.Antecedent(np.linspace(-span, span, 101), name)
        for i in range(5):
            v[LABELS[i]] = fuzz.trimf(v.universe, list(tri(span, i)))
        ants[name] = v
    u = ctrl.Consequent(np.linspace(-10, 10, 101), "u")
    for i in range(5):
        u[LABELS[i]] = fuzz.trimf(u.universe, list(out_tri(i)))
    sk_rules = [ctrl.Rule(ants["e1"][c] & ants["e2"][r], u[o]) for c, r, o in rules()]
    sim = ctrl.ControlSystemSimulation(ctrl.ControlSystem(sk_rules), cache=False)

    def one(x):
        sim.input["e1"] = float(x[0])
        sim.input["e2"] = float(x[1])
        sim.compute()
        return float(sim.output["u"])

    single = timed_single(one, X, budget=1.0, max_calls=3000)
    out["scikit-fuzzy/mamdani"] = {"single": single, "batch_rows_per_s": 1.0 / single, "y": [one(x) for x in X]}
    return out


# ---------------------------------------------------------------- ours

def ours(n_compare, n_batch):
    from adaptfuzz import io
    out = {}
    X = rows(n_compare)
    Xb = rows(n_batch, seed=2)
    for kind in ("ts", "mamdani"):
        s = io.loads_fll(fll(kind), f"paper_{kind}.fll")
        single = timed_single(lambda x, s=s: s.evaluate(x), [list(x) for x in X], budget=1.0)
        bt, bn = timed_batch(s.evaluate, Xb)
        out[f"adaptfuzz FuzzySystem/{kind}"] = {"single": single, "batch_rows_per_s": bn / bt, "y": s.evaluate(X)[:, 0].tolist()}
        if kind == "ts":
            grid, theta = s.to_grid()
            single = timed_single(lambda x: grid.evaluate(x, theta), [np.array([x]) for x in X], budget=1.0)
            bt, bn = timed_batch(lambda M: grid.evaluate(M, theta), Xb)
            out["adaptfuzz GridFls/ts"] = {"single": single, "batch_rows_per_s": bn / bt, "y": grid.evaluate(X, theta).tolist()}
    return out


def core_bench(root: Path):
    """Criterion figures of crates/core/benches/fuzzy_eval.rs (if cargo is available)."""
    try:
        r = subprocess.run(["cargo", "bench", "-p", "adaptfuzz-core", "--bench", "fuzzy_eval", "--", "--warm-up-time", "1",
                            "--measurement-time", "3", "paper_25_rules/"], cwd=root, capture_output=True, text=True, timeout=900)
    except (OSError, subprocess.TimeoutExpired):
        return {}
    res, name = {}, None
    for line in r.stdout.splitlines():
        if line.startswith("paper_25_rules/"):
            name = line.split()[0]
        if "time:" in line and name:
            parts = line.split("[")[1].split("]")[0].split()
            res[name] = f"{parts[2]} {parts[3]}"  # the median estimate
            name = None
    return res


# ---------------------------------------------------------------- .fll engines against fuzzylite C++

# the Mamdani systems of the targets, and a small Takagi-Sugeno one for reference
FLL_SYSTEMS = ("mamdani_SimpleDimmer", "mamdani_matlab_tipper", "paper_mamdani", "takagi-sugeno_SimpleDimmer")


def fll_files(conformance: Path, tmp: Path) -> dict[str, Path]:
    files = {name: conformance / f"{name}.fll" for name in FLL_SYSTEMS if name != "paper_mamdani"}
    files["paper_mamdani"] = tmp / "paper_mamdani.fll"
    files["paper_mamdani"].write_text(fll("mamdani"))
    return files


def fll_rows(path: Path, n: int, seed: int = 7) -> np.ndarray:
    """n rows uniform over each input's range (read from the .fll file)."""
    ranges = []
    current = None
    for line in path.read_text().splitlines():
        t = line.strip()
        if t.startswith("InputVariable:"):
            current = True
        elif t.startswith(("OutputVariable:", "RuleBlock:")):
            current = None
        elif current and t.startswith("range:"):
            lo, hi = map(float, t.split()[1:3])
            ranges.append((lo, hi))
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(lo, hi, n) for lo, hi in ranges])


def fll_peer(files: dict, rows: dict, repeats: int) -> dict:
    """pyfuzzylite 8's vectorised process() over the rows: seconds per row (best of repeats), outputs."""
    import fuzzylite as fl
    out = {}
    for name, path in files.items():
        e = fl.FllImporter().from_file(path)
        X = np.loadtxt(rows[name], ndmin=2)
        best = np.inf
        for _ in range(repeats):
            e.input_values = X
            t0 = time.perf_counter()
            e.process()
            best = min(best, (time.perf_counter() - t0) / len(X))
        out[name] = {"per_row": best, "y": np.asarray(e.output_values).reshape(len(X), -1)[:, 0].tolist()}
    return out


def fll_section(args) -> str:
    """Rounds of (fuzzylite C++, adaptfuzz on one thread, pyfuzzylite vectorised) on each system."""
    import shutil
    import tempfile
    conf = os.environ.get("ADAPTFUZZ_CONFORMANCE")
    if not conf:
        raise SystemExit("--fll: set ADAPTFUZZ_CONFORMANCE to the conformance folder (SimpleDimmer, tipper)")
    from adaptfuzz import io
    tmp = Path(tempfile.mkdtemp())
    files = fll_files(Path(conf), tmp)
    driver = tmp / "time_fll"
    src = Path(__file__).resolve().parent / "fuzzylite" / "time_fll.cpp"
    cxx = shutil.which("g++") or shutil.which("c++")
    r = subprocess.run([cxx, "-O2", "-o", str(driver), str(src), "-lfuzzylite"], capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"--fll: compiling {src} failed (apt-get install -y libfuzzylite-dev):\n{r.stderr[-2000:]}")
    version = subprocess.run(["dpkg-query", "-W", "-f=${Version}", "libfuzzylite-dev"], capture_output=True, text=True).stdout.strip()
    rows, rowfile, systems = {}, {}, {}
    for name, path in files.items():
        rows[name] = fll_rows(path, args.fll_rows)
        rowfile[name] = tmp / f"{name}.rows"
        np.savetxt(rowfile[name], rows[name], fmt="%.17g")
        systems[name] = io.read_fll(path)
    load0 = os.getloadavg()
    cpp = {k: [] for k in files}
    ours = {k: [] for k in files}
    peer = {k: [] for k in files}
    peer_y, checksum = {}, {}
    for _ in range(args.fll_rounds):
        for name in files:
            r = subprocess.run([str(driver), str(files[name]), str(rowfile[name]), "3"], capture_output=True, text=True, check=True)
            lines = r.stdout.split("\n")
            cpp[name].append(min(float(v) for v in lines[:3]) * 1e-9)
            checksum[name] = float(lines[3].split()[1])
            s, X = systems[name], rows[name]
            best = np.inf
            for _ in range(3):
                t0 = time.perf_counter()
                s.evaluate(X)
                best = min(best, (time.perf_counter() - t0) / len(X))
            ours[name].append(best)
        if args.peers_python:
            out = tmp / "fll_peer.json"
            r = subprocess.run([args.peers_python, __file__, "--fll-peer", str(out), "--fll-files", json.dumps({k: str(v) for k, v in files.items()}),
                                "--fll-rowfiles", json.dumps({k: str(v) for k, v in rowfile.items()})], capture_output=True, text=True)
            if r.returncode != 0:
                raise SystemExit(f"pyfuzzylite failed: {r.stderr[-1500:]}")
            for name, v in json.loads(out.read_text()).items():
                peer[name].append(v["per_row"])
                peer_y[name] = np.array(v["y"], dtype=float)
    load1 = os.getloadavg()
    lines = ["## Mamdani .fll engines: adaptfuzz against fuzzylite 6 C++ and pyfuzzylite 8, one core", "",
             f"Machine: {platform.machine()}, {os.cpu_count()} cores shared with other work, {platform.platform()}. "
             f"Date: {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}. Load average (1 min) {load0[0]:.1f} at the start, "
             f"{load1[0]:.1f} at the end: medians over {args.fll_rounds} interleaved rounds, each the best of 3 passes over "
             f"{args.fll_rows} rows, so that the three engines see the same load.", "",
             f"fuzzylite C++: Debian libfuzzylite-dev {version}, engine->process() per row, driver "
             "benchmarks/fuzzylite/time_fll.cpp (g++ -O2). adaptfuzz: FuzzySystem.evaluate(X) on one thread "
             "(RAYON_NUM_THREADS=1), the core's per-row evaluation. pyfuzzylite 8.0.6: input_values = X; process() "
             "(numpy-vectorised over the rows).", "",
             "| system | fuzzylite C++ per row | adaptfuzz per row (one thread) | pyfuzzylite 8 per row | adaptfuzz vs C++ | adaptfuzz vs pyfuzzylite | max abs diff vs pyfuzzylite | checksum diff vs C++ |",
             "|---|---|---|---|---|---|---|---|"]
    for name in files:
        c, o = float(np.median(cpp[name])), float(np.median(ours[name]))
        p = float(np.median(peer[name])) if peer[name] else float("nan")
        y = systems[name].evaluate(rows[name])[:, 0]
        diff = float(np.nanmax(np.abs(y - peer_y[name]))) if name in peer_y else float("nan")
        cs = abs(float(np.nansum(y)) - checksum[name])
        lines.append(f"| {name} | {fmt_time(c)} | {fmt_time(o)} | {fmt_time(p)} | {c / o:.1f}x | {p / o:.1f}x | {diff:.2g} | {cs:.2g} |")
    lines += ["", "Targets (the three Mamdani systems): adaptfuzz >= 5x fuzzylite C++ per evaluation and >= 5x pyfuzzylite's "
              "vectorised evaluation per core. paper_mamdani is the 25-rule system of the section above (min AND, Centroid 100); "
              "the Takagi-Sugeno row is for reference. Checksum diff: |sum of adaptfuzz's outputs - sum of fuzzylite C++'s| over "
              "the rows (the same engine semantics); max abs diff: the largest difference from pyfuzzylite 8's outputs row by row.",
              "", "Reproduce (the docstring of benchmarks/bench_fuzzy.py says how to make the pyfuzzylite venv):", "",
              "```", "apt-get install -y libfuzzylite-dev fuzzylite",
              "ADAPTFUZZ_CONFORMANCE=../shared/conformance python3 benchmarks/bench_fuzzy.py --fll --peers-python /tmp/fuzzpeers/bin/python",
              "```"]
    return "\n".join(lines) + "\n"


def load_average() -> str:
    try:
        return " ".join(Path("/proc/loadavg").read_text().split()[:3])
    except OSError:
        return "n/a"


def engine_files(root: Path) -> list[Path]:
    """Every .fll engine of the conformance directory and of the tests' pyfuzzylite data."""
    conf = os.environ.get("ADAPTFUZZ_CONFORMANCE")
    files = sorted(Path(conf).glob("*.fll")) if conf else []
    return files + sorted((root / "tests" / "data" / "pyfuzzylite8").glob("*.fll"))


def per_row(fn, X, rounds_out: list) -> None:
    t = time.perf_counter()
    fn(X)
    rounds_out.append((time.perf_counter() - t) / len(X))


def engines_section(args) -> str:
    """adaptfuzz against pyfuzzylite's process() on every engine both load; exact against sampled."""
    from adaptfuzz import FuzzySystem, io

    import fuzzylite as fl

    root = Path(__file__).resolve().parents[1]
    load_before = load_average()
    table, exact = [], []
    for path in engine_files(root):
        try:
            ours = io.read_fll(path)
            theirs = fl.FllImporter().from_file(str(path))
        except Exception as e:  # noqa: BLE001 - a file one of the two cannot load is left out, and said so
            table.append(f"| {path.name} | not loaded: {type(e).__name__} | | | |")
            continue
        X = fll_rows(path, args.fll_rows)

        def peer(M, e=theirs):
            for i, v in enumerate(e.input_variables):
                v.value = M[:, i]
            e.process()

        try:
            peer(X[:2])
        except Exception as e:  # noqa: BLE001 - some of pyfuzzylite's activation methods take scalars only
            table.append(f"| {path.name} | | pyfuzzylite cannot process rows in a vector: {str(e)[:60]} | | |")
            continue
        a, b = [], []
        for _ in range(args.fll_rounds):
            per_row(ours.evaluate, X, a)
            per_row(peer, X, b)
        ma, mb = float(np.median(a)), float(np.median(b))
        table.append(f"| {path.name} | {ma * 1e9:.0f} | {mb * 1e9:.0f} | {mb / ma:.1f} | {len(X)} |")
        spec = ours.spec()
        changed = False
        for o in spec["outputs"]:
            d = (o.get("defuzzifier") or "").split()
            if d and d[0] in ("Centroid", "Bisector", "MeanOfMaximum", "SmallestOfMaximum", "LargestOfMaximum", "CenterOfSums"):
                o["defuzzifier"] = f"{d[0]} exact"
                changed = True
        if not changed:
            continue
        try:
            ex = FuzzySystem(spec)
        except Exception as e:  # noqa: BLE001 - exact applies to piecewise-linear outputs only
            exact.append(f"| {path.name} | refused: {str(e)[:90]} | | | |")
            continue
        c, d = [], []
        for _ in range(args.fll_rounds):
            per_row(ours.evaluate, X, c)
            per_row(ex.evaluate, X, d)
        diff = float(np.nanmax(np.abs(ours.evaluate(X) - ex.evaluate(X))))
        exact.append(f"| {path.name} | {np.median(c) * 1e9:.0f} | {np.median(d) * 1e9:.0f} | {np.median(c) / np.median(d):.2f} | {diff:.2g} |")
    lines = ["## Fuzzy engines: adaptfuzz evaluate(X) against pyfuzzylite's vectorised process(), one core", "",
             f"Machine: {platform.machine()}, {os.cpu_count()} cores; load average {load_before} before, {load_average()} after "
             f"(a shared machine: absolute figures are inflated, the ratios compare like with like in one run). "
             f"Date: {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}. pyfuzzylite {fl.__version__}, numpy {np.__version__}. "
             f"Medians of {args.fll_rounds} interleaved rounds; RAYON_NUM_THREADS=1.", "",
             "Reproduce: `ADAPTFUZZ_CONFORMANCE=../shared/conformance python3 benchmarks/bench_fuzzy.py --engines`", "",
             "| engine | adaptfuzz ns/row | pyfuzzylite ns/row | pyfuzzylite / adaptfuzz | rows |", "|---|---|---|---|---|", *table, "",
             "### Exact defuzzification against the file's sampled one", "",
             "The same engine with each integral defuzzifier's resolution replaced by `exact` (where its outputs are piecewise linear).", "",
             "| engine | sampled ns/row | exact ns/row | sampled / exact | max abs difference |", "|---|---|---|---|---|", *exact]
    return "\n".join(lines) + "\n"


def fmt_time(s):
    return f"{s * 1e9:.0f} ns" if s < 1e-6 else (f"{s * 1e6:.2f} us" if s < 1e-3 else f"{s * 1e3:.2f} ms")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--peers-python", help="interpreter with scikit-fuzzy, simpful, pyfuzzylite (skipped if absent)")
    ap.add_argument("--out", default=None, help="markdown file for the results (default: its section of benchmarks/RESULTS.md)")
    ap.add_argument("--compare", type=int, default=500, help="rows on which outputs are compared")
    ap.add_argument("--batch", type=int, default=1_000_000, help="rows of the batch timings")
    ap.add_argument("--no-core", action="store_true", help="skip the criterion bench")
    ap.add_argument("--fll", action="store_true", help="Mamdani .fll engines against fuzzylite C++ and pyfuzzylite (one core)")
    ap.add_argument("--fll-rows", type=int, default=20000, help="rows per system and pass with --fll")
    ap.add_argument("--fll-rounds", type=int, default=5, help="interleaved rounds with --fll")
    ap.add_argument("--engines", action="store_true", help="every .fll engine against pyfuzzylite's process(), and exact against sampled (one core)")
    ap.add_argument("--fll-peer", help=argparse.SUPPRESS)
    ap.add_argument("--fll-files", help=argparse.SUPPRESS)
    ap.add_argument("--fll-rowfiles", help=argparse.SUPPRESS)
    ap.add_argument("--peer-mode", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--peer-out", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.fll_peer:
        res = fll_peer(json.loads(args.fll_files), json.loads(args.fll_rowfiles), repeats=3)
        Path(args.fll_peer).write_text(json.dumps(res))
        return 0
    if args.engines:
        os.environ["RAYON_NUM_THREADS"] = "1"  # before adaptfuzz starts its thread pool
        publish(engines_section(args), "bench_fuzzy_engines", args.out)
        return 0
    if args.fll:
        os.environ["RAYON_NUM_THREADS"] = "1"  # before adaptfuzz starts its thread pool
        publish(fll_section(args), "bench_fuzzy_fll", args.out)
        return 0
    if args.peer_mode:
        Path(args.peer_out).write_text(json.dumps(peers(args.compare, min(args.batch, 100_000))))
        return 0
    root = Path(__file__).resolve().parents[1]
    results = ours(args.compare, args.batch)
    peer_note = ""
    if args.peers_python:
        import tempfile
        tmp = Path(tempfile.mkdtemp()) / "peers.json"
        r = subprocess.run([args.peers_python, __file__, "--peer-mode", "--peer-out", str(tmp), "--compare", str(args.compare),
                            "--batch", str(args.batch)], capture_output=True, text=True)
        if r.returncode == 0:
            results.update(json.loads(tmp.read_text()))
            vers = subprocess.run([args.peers_python, "-c", "import importlib.metadata as m;print(', '.join(f'{p} {m.version(p)}' for p in ['scikit-fuzzy','simpful','pyfuzzylite','numpy']))"],
                                  capture_output=True, text=True).stdout.strip()
            peer_note = f"Peers ({vers}) ran in a separate interpreter ({args.peers_python}); batch rows for pyfuzzylite: {min(args.batch, 100_000)} (its vectorised process()); simpful and scikit-fuzzy have no batch API: their batch figure is 1 / single."
        else:
            peer_note = f"peers failed: {r.stderr.strip()[-500:]}"
    core = {} if args.no_core else core_bench(root)
    lines = ["## Fuzzy systems: adaptfuzz against scikit-fuzzy, simpful and pyfuzzylite", "",
             f"Machine: {platform.machine()}, {os.cpu_count()} cores, {platform.platform()}, Python {platform.python_version()}. "
             f"Date: {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}. Shared machine: figures are noisy, compare within one run.", "",
             "System: the paper's 2 inputs x 5 triangles, 25 rules (Table 1). `ts`: product AND, weighted average of constants. "
             "`mamdani`: min AND, min implication, max aggregation, centroid (resolution 100; scikit-fuzzy 101-point universe; simpful 1000 subdivisions).", "",
             "Reproduce: `python3 benchmarks/bench_fuzzy.py --peers-python /tmp/fuzzpeers/bin/python` (the docstring says how to make the venv).", ""]
    if core:
        lines += ["### Core (Rust, criterion, `cargo bench -p adaptfuzz-core --bench fuzzy_eval`)", "", "| benchmark | median per evaluation |", "|---|---|"]
        lines += [f"| {k} | {v} |" for k, v in core.items()]
        lines += [""]
    ref = {"ts": np.array(results["adaptfuzz FuzzySystem/ts"]["y"]), "mamdani": np.array(results["adaptfuzz FuzzySystem/mamdani"]["y"])}
    lines += ["### From Python", "", "| engine / system | one evaluation | batch (rows/s) | max abs diff vs adaptfuzz |", "|---|---|---|---|"]
    for k, v in sorted(results.items(), key=lambda kv: (kv[0].split("/")[1], kv[1]["single"])):
        kind = k.split("/")[1]
        d = np.nanmax(np.abs(np.array(v["y"]) - ref[kind]))
        lines.append(f"| {k} | {fmt_time(v['single'])} | {v['batch_rows_per_s']:.3g} | {d:.2g} |")
    g, f = results["adaptfuzz GridFls/ts"], results["adaptfuzz FuzzySystem/ts"]
    lines += ["", "### Targets", "",
              f"- core, grid system: {core.get('paper_25_rules/grid_fls', 'n/a')} per evaluation (target <= 30 ns)",
              f"- core, general engine of the same size: {core.get('paper_25_rules/general_weighted_average', 'n/a')} (target <= 500 ns)",
              f"- Python, one evaluation: FuzzySystem {fmt_time(f['single'])}, GridFls {fmt_time(g['single'])} (target <= 2 us)",
              f"- Python, batch on the grid system: {g['batch_rows_per_s']:.3g} evaluations/s (target >= 1e7)"]
    if peer_note:
        lines += ["", peer_note]
    publish("\n".join(lines) + "\n", "bench_fuzzy", args.out)
    return 0


def publish(text: str, section: str, out: str | None) -> None:
    """Print the results and write them to `out`, or to their section of benchmarks/RESULTS.md."""
    print(text)
    if out:
        Path(out).write_text(text)
        return
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from results import write_section

    write_section(section, text)


if __name__ == "__main__":
    sys.exit(main())
