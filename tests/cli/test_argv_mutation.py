"""Generated command lines: every command with valid, bad and hostile arguments, called in-process
through ``main(argv)``. The only outcomes allowed: exit status 0, or 2 with exactly one line on
stderr starting "adaptfuzz: error:" (and 1 for ``run --strict`` of a run that fails its verdict). Runs are shortened (few control periods, no figures) and
under small budgets, so that a case takes milliseconds; an alarm fails a case that hangs."""

from __future__ import annotations

import contextlib
import io
import signal
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from adaptfuzz.cli import main

FIS = Path(__file__).resolve().parents[1] / "data" / "pyfuzzylite8"
SYSTEMS = sorted(str(p) for p in FIS.glob("*.fll"))[:3]
NUMBERS = st.sampled_from(["0", "-1", "-4", "1", "2", "3", "1.5", "nan", "inf", "-inf", "1e400", "99999999999999999999", "",
                           "x", "--", "0x10", "1e-300"])
WORDS = st.sampled_from(["paper", "wang", "swingup", "theorem1", "paper-montecarlo", "nope", "", "..", "/", "/etc/passwd",
                         "/dev/null", "-", "--help", "a=b", "ü", "\x00x"])
SETS = st.sampled_from(["controller.gamma=500", "controller.gamma=-1", "controller.gamma=nan", "controller.gamma=true",
                        "controller.fuzzy.sets=1000", "controller.fuzzy.sets=-5", "simulation.ts=30", "simulation.substeps=1.5",
                        "actuator.delay=-1", "initial.x0=[inf,0]", "name=../../x", "name=a/b", "bogus.key=1",
                        "controller.design.q[9]=1", "x", "=", "controller..gamma=1", "simulation.log_every=0",
                        "simulation.log_every=5", "simulation.max_log_bytes=\"1 KB\"", "metrics.max_abs_u=-1",
                        "metrics.max_abs_u=1", "controller.fuzzy.breakpoints=[[-1,0,1],[-1,0,1]]"])
#: What keeps a run short: a few control periods, the steady window from 0.
SHORT = ["--set", "simulation.t_end=0.02", "--set", "simulation.ts=0.001", "--set", "metrics.steady_from=0"]


def pairs(*options):
    """Zero or more (option, value) pairs drawn from ``options`` = [(flag, strategy of values)]."""
    return st.lists(st.sampled_from(options).flatmap(lambda o: st.tuples(st.just(o[0]), o[1])), max_size=4).map(
        lambda ps: [x for p in ps for x in p])


@st.composite
def argv(draw, out: str):
    cmd = draw(st.sampled_from(["run", "config", "compare", "fis", "export", "montecarlo", "study", "bogus", "--help", ""]))
    opts = pairs(("--set", SETS), ("--out", st.sampled_from([out, "/dev/null/x", "/etc/passwd", ""])), ("--bogus", NUMBERS))
    if cmd == "run":
        tail = [draw(WORDS), *SHORT, "--no-figures", "--out", out, *draw(opts),
                *draw(pairs(("--trajectory", st.sampled_from(["csv", "npz", "none", "auto", "bad"])), ("--strict", st.just(""))))]
    elif cmd == "config":
        tail = [draw(st.sampled_from(["show", "list", "check", "nope"])), draw(WORDS), *draw(opts)]
    elif cmd == "compare":
        tail = [draw(st.sampled_from(["paper", "nope"])), "--controllers",
                draw(st.sampled_from(["pid", "lqr", "", ",", "nope", "pid,nope"])),
                "--scenarios", draw(st.sampled_from(["nominal", "saturation", "nope", ""])), "--no-figures", "--out", out]
    elif cmd == "fis":
        sub = draw(st.sampled_from(["show", "eval", "convert", "plot", "nope"]))
        f = draw(st.sampled_from(SYSTEMS + ["/nope.fis", "/etc/passwd", out]))
        tail = [sub, f, *draw(pairs(("--input", st.sampled_from(["0,0", "1", "nan,nan", "x,y", "", "1e308,-1e308"])),
                                    ("--resolution", NUMBERS), ("--points", NUMBERS),
                                    ("--out", st.sampled_from([f"{out}/o", "/etc/passwd", "/dev/null/x"]))))]
        if sub == "convert":
            tail.insert(2, draw(st.sampled_from([f"{out}/c.fis", f"{out}/c.fll", f"{out}/c.txt", "/dev/null/x.fll"])))
    elif cmd == "export":
        tail = ["c", draw(st.sampled_from(["paper", "wang", "nope"])), "--out", draw(st.sampled_from([out, "/dev/null/x"])),
                *draw(pairs(("--prefix", st.sampled_from(["afz", "", "1x", "a b", "int"])), ("--real", st.sampled_from(["float", "half"]))))]
    elif cmd == "montecarlo":
        tail = [draw(st.sampled_from(["paper-montecarlo", "paper", "nope"])), "--no-figures", "--quiet", *SHORT,
                "--out", out, "--runs", draw(st.sampled_from(["1", "2", "0", "-3", "x"])),
                *draw(pairs(("--chunk", NUMBERS), ("--seed", NUMBERS), ("--db", st.sampled_from([out, f"{out}/m.db", "/etc/passwd/x.db", "/dev/null"]))))]
    elif cmd == "study":
        tail = ["gamma", "paper", *SHORT, "--out", out, "--quiet", "--points", draw(st.sampled_from(["2", "0", "-1", "x"])),
                *draw(pairs(("--min", NUMBERS), ("--max", NUMBERS)))]
    else:
        tail = draw(st.lists(st.sampled_from(["x", "-h", "--version", ""]), max_size=2))
    return [a for a in [cmd, *tail] if a != ""] if cmd else tail


def call(args: list[str]) -> tuple[int, str]:
    err = io.StringIO()

    def hung(signum, frame):
        raise TimeoutError(f"hung: {args}")

    old = signal.signal(signal.SIGALRM, hung)
    signal.alarm(60)
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            try:
                code = main(args)
            except SystemExit as exc:
                code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    return code, err.getvalue()


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    return str(tmp_path_factory.mktemp("argv"))


@pytest.fixture(autouse=True)
def small_budgets(monkeypatch):
    monkeypatch.setenv("ADAPTFUZZ_MAX_STEPS", "200000")
    monkeypatch.setenv("ADAPTFUZZ_MAX_LOG_BYTES", "50 MB")
    monkeypatch.setenv("ADAPTFUZZ_MAX_GRID_POINTS", "20000")


@pytest.mark.slow
@settings(max_examples=1500, deadline=None, suppress_health_check=list(HealthCheck), database=None, derandomize=True)
@given(data=st.data())
def test_any_command_line_exits_0_or_2_with_one_line(out, data):
    args = data.draw(argv(out))
    code, err = call(args)
    assert code in (0, 2) or (code == 1 and "--strict" in args), (args, code, err)   # --strict: 1 on a failed verdict
    if code == 2:
        lines = err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("adaptfuzz: error: "), (args, err)


@pytest.mark.parametrize("args, message", [
    (["montecarlo", "paper-montecarlo", "--chunk", "0"], "--chunk: must be > 0, got 0"),
    (["montecarlo", "paper-montecarlo", "--chunk", "-4"], "--chunk: must be > 0, got -4"),
    (["compare", "paper", "--controllers", "nope"], "--controllers: unknown controller 'nope'"),
    (["run", "paper", "--trajectory", "bad"], "argument --trajectory: invalid choice"),
    (["fis", "plot", "FILE", "--out", "OUT", "--points", "0"], "--points: must be an integer >= 2"),
    (["fis", "plot", "FILE", "--out", "OUT", "--points", "5000"], "25,000,000 samples are over the budget"),
    (["fis", "plot", "FILE", "--out", "FILE/x"], "--out: FILE is a file, not a folder"),
    (["compare", "paper", "--controllers", "pid", "--out", "FILE/x", "--no-figures"], "--out: FILE is a file, not a folder"),
    (["study", "gamma", "--out", "FILE", "--points", "2", "--quiet"], "--out: FILE is a file, not a folder"),
    (["export", "c", "paper", "--out", "FILE"], "--out: FILE is a file, not a folder"),
    (["montecarlo", "paper-montecarlo", "--out", "FILE", "--quiet"], "--out: FILE is a file, not a folder"),
    (["study", "gamma", "--points", "0"], "--points: must be >= 2, got 0"),
    (["study", "gamma", "--min", "-1"], "--min: must be a finite gain > 0, got -1"),
])
def test_findings_exit_2_naming_the_argument(args, message, out):
    args = [a.replace("FILE", SYSTEMS[0]) if "FILE" in a else f"{out}/plot" if a == "OUT" else a for a in args]
    code, err = call(args)
    message = message.replace("FILE", SYSTEMS[0])
    assert code == 2 and err.count("\n") == 1 and err.startswith("adaptfuzz: error: ") and message in err, err


def test_compare_help_prints_percent_once():
    text = io.StringIO()
    with contextlib.redirect_stdout(text), pytest.raises(SystemExit):
        main(["compare", "--help"])
    assert "mass+50%" in text.getvalue() and "%%" not in text.getvalue()
