"""Generated bad input: every packaged experiment with its keys and values mutated (types, signs,
zero, NaN, inf, huge, wrong lengths, unknown keys, conflicting keys, keys removed).

Each case is shortened to a few dozen control periods and run under small budgets (so that a
mutation asking for a long run or a huge rule table is refused in milliseconds, as the budgets
promise), with an alarm that fails a case running past its deadline. The only outcomes allowed are
a successful run or an AdaptfuzzError whose message is one line naming a key."""

from __future__ import annotations

import copy
import math
import signal
from contextlib import contextmanager

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from adaptfuzz import simulate
from adaptfuzz.config import Experiment
from adaptfuzz.config.experiment import packaged_experiments

# The mutations feed the design maths huge, NaN and infinite gains on purpose: scipy's Riccati and
# Lyapunov solvers and numpy warn on the way (overflow, QZ failed) before the outcome checked here,
# a clean run or a one-line AdaptfuzzError. Those warnings are the input's, not a defect's.
# Slow as a whole: every packaged experiment mutated in hundreds of ways, two to three minutes here.
pytestmark = [pytest.mark.filterwarnings("ignore::RuntimeWarning", "ignore::scipy.linalg.LinAlgWarning"), pytest.mark.slow]
from adaptfuzz.errors import AdaptfuzzError

PACKAGED = packaged_experiments()
#: A case runs past this many seconds: a hang.
DEADLINE = 20


def short(name: str) -> dict:
    """The packaged experiment cut to 40 control periods, its steady window from 0."""
    cfg = copy.deepcopy(Experiment.load(name).config)
    cfg.pop("montecarlo", None)
    cfg.pop("compare", None)
    sim = cfg.setdefault("simulation", {})
    ts = float(Experiment.load(name).built.settings.ts)
    sim["t_end"] = 40 * ts
    cfg.setdefault("metrics", {})["steady_from"] = 0.0
    return cfg


BASES = {n: short(n) for n in PACKAGED}


def leaves(node, prefix=()):
    """Every (path, value) of a configuration, list items included."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield from leaves(v, prefix + (k,))
        if prefix:
            yield prefix, node
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from leaves(v, prefix + (i,))
        yield prefix, node
    else:
        yield prefix, node


LEAVES = {n: [p for p, _ in leaves(c) if p] for n, c in BASES.items()}
TABLES = {n: [p for p, v in leaves(c) if isinstance(v, dict)] + [()] for n, c in BASES.items()}

SPECIAL = [0, -1, 1, 0.0, -0.0, -1e-300, 1e-300, 1e308, -1e308, math.nan, math.inf, -math.inf, 2 ** 63, 2 ** 64 + 1,
           -(2 ** 63), 10 ** 30, True, False, "", "x", "pi/0", "inf", "-inf", "nan", "1e999", [], [[]], {}, None,
           "../../x", "a/b", ".."]
VALUES = st.one_of(
    st.sampled_from(SPECIAL),
    st.integers(-10 ** 20, 10 ** 20),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=6),
    st.lists(st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-5, 5)), max_size=6),
    st.dictionaries(st.sampled_from(["type", "x", "amplitude", "sets"]), st.integers(-3, 3), max_size=2),
)
#: Pairs of keys that say the same thing twice.
CONFLICTS = [(("controller", "fuzzy", "breakpoints"), [[-1.0, 0.0, 1.0], [-1.0, 0.0, 1.0]]),
             (("controller", "centres"), [[-1.0, 0.0, 1.0], [-1.0, 0.0, 1.0]]),
             (("controller", "widths"), [0.5, 0.5])]


def at(cfg, path):
    node = cfg
    for t in path[:-1]:
        node = node[t]
    return node, path[-1]


@st.composite
def mutated(draw, name):
    cfg = copy.deepcopy(BASES[name])
    ops = []
    for _ in range(draw(st.integers(1, 3))):
        op = draw(st.sampled_from(["set", "set", "set", "delete", "unknown", "length", "conflict"]))
        paths = [p for p, _ in leaves(cfg) if p]
        if op in ("set", "delete", "length") and paths:
            path = draw(st.sampled_from(paths))
            parent, key = at(cfg, path)
            if op == "set":
                parent[key] = copy.deepcopy(draw(VALUES))
            elif op == "delete":
                if isinstance(parent, dict):
                    del parent[key]
                else:
                    parent.pop(key)
            elif isinstance(parent[key], list):
                lst = parent[key]
                if draw(st.booleans()) and lst:
                    lst.pop()
                else:
                    lst.append(copy.deepcopy(lst[-1]) if lst else 1.0)
            ops.append((op, path))
        elif op == "unknown":
            tables = [p for p, v in leaves(cfg) if isinstance(v, dict) and p] + [()]
            path = draw(st.sampled_from(tables))
            node = cfg
            for t in path:
                node = node[t]
            node[draw(st.sampled_from(["bogus", "Ts", "t_End", "mp_", "gama"]))] = copy.deepcopy(draw(VALUES))
            ops.append((op, path))
        else:
            path, value = draw(st.sampled_from(CONFLICTS))
            node = cfg
            for t in path[:-1]:
                node = node.setdefault(t, {}) if isinstance(node, dict) else node
            if isinstance(node, dict):
                node[path[-1]] = copy.deepcopy(value)
            ops.append((op, path))
    return cfg, ops


@contextmanager
def deadline(seconds: int):
    def hung(signum, frame):
        raise TimeoutError(f"a case ran past {seconds} s")

    old = signal.signal(signal.SIGALRM, hung)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


@pytest.fixture(autouse=True)
def small_budgets(monkeypatch):
    monkeypatch.setenv("ADAPTFUZZ_MAX_STEPS", "200000")
    monkeypatch.setenv("ADAPTFUZZ_MAX_LOG_BYTES", "50 MB")
    monkeypatch.setenv("ADAPTFUZZ_MAX_RULES", "5000")


def outcome(cfg) -> str:
    """Build and run a configuration: "ran", or the one-line message of its AdaptfuzzError."""
    with deadline(DEADLINE):
        try:
            r = simulate(Experiment.from_dict(cfg, "mutated.toml"))
        except AdaptfuzzError as exc:
            msg = str(exc)
            assert msg and "\n" not in msg, f"not one line: {msg!r}"
            assert msg.startswith("mutated.toml: "), f"does not name the file: {msg!r}"
            assert len(msg) > len("mutated.toml: ") + 3, msg
            return msg
    assert r.status in ("ok", "diverged") and r.verdict in ("pass", "fail")
    return "ran"


@pytest.mark.slow
@pytest.mark.parametrize("name", PACKAGED)
@settings(max_examples=1500, deadline=None, suppress_health_check=list(HealthCheck), database=None, derandomize=True)
@given(data=st.data())
def test_mutated_experiments_run_or_fail_cleanly(name, data):
    cfg, ops = data.draw(mutated(name))
    outcome(cfg)


@settings(max_examples=1000, deadline=None, suppress_health_check=list(HealthCheck), database=None, derandomize=True)
@given(name=st.sampled_from(PACKAGED), value=VALUES, data=st.data())
def test_a_bad_value_blames_its_own_table(name, value, data):
    """One leaf set to a bad value: the error names the key's table (or the whole file's name / a
    table the value reaches by design: the plant's tracked states size the controller); a boolean
    where a number was is never run as one."""
    cfg = copy.deepcopy(BASES[name])
    path = data.draw(st.sampled_from(LEAVES[name]))
    parent, key = at(cfg, path)
    was = parent[key]
    parent[key] = copy.deepcopy(value)
    msg = outcome(cfg)
    number = isinstance(was, (int, float)) and not isinstance(was, bool)
    assert not (msg == "ran" and number and isinstance(value, bool)), f"{path} = {value!r} taken as a number"
    if msg != "ran":
        where = msg.split(": ", 2)[1]
        allowed = {path[0], ""} | ({"controller", "initial", "sensor", "simulation"} if path[0] == "plant" else set()) \
            | ({"metrics"} if path[0] == "simulation" else set())
        assert where.split(".")[0].split("[")[0] in allowed or where == "name", (path, value, msg)
