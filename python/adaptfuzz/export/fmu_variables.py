"""The variables of the exported FMU: its inputs, the output u, Ts, the tunable parameters and
Theta-hat, each as a block of one or more elements with its FMI attributes and where the C finds it
(docs/export.md, "Ports and parameters"). The C that reads and writes them is the template
``templates/fmi/common.c``; this module says what they are.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .c import TUNABLE

__all__ = ["Variable", "variables", "state_names", "PER_RULE"]

#: The controller's fields that hold one value per rule (``gamma`` also when the FMU shows one value).
PER_RULE = ("gamma", "lower", "upper")
_DESCRIPTIONS = {
    "b_hat": "estimate of the input gain: E1 = b_hat (last row of P) . e",
    "gamma": "adaptation gain Gamma (eq. 16), one value for every rule",
    "radius": "projection: radius of the ball ||Theta-hat|| <= radius",
    "lower": "box projection: lower bound of Theta-hat",
    "upper": "box projection: upper bound of Theta-hat",
    "sigma": "sigma-modification: leakage",
    "threshold": "switching sigma: ||Theta-hat|| where the leakage starts",
    "nu": "e-modification: leakage per |E1|",
    "width": "dead zone on E1: half-width",
}


@dataclass
class Variable:
    """One variable of the FMU: a scalar, or an array of ``count`` elements (``theta``, ``gamma``).

    FMI 2.0 gives each element a value reference (``first`` .. ``first + count - 1``, named
    ``name[1]`` ..); FMI 3.0 gives the block one (its position) and an array dimension.

    Parameters
    ----------
    name : str
        The variable's name (``u``, ``x1``, ``gamma``, ``theta``...).
    count : int
        Its number of elements.
    array : bool
        Whether it is an array (else one value, ``count`` = 1).
    causality, variability : str
        Its FMI causality ("input", "output", "parameter", "local") and variability.
    initial : str or None
        Its FMI ``initial`` attribute.
    start : list of float or None
        Its start values.
    description : str
        Its description in ``modelDescription.xml``.
    access : {"u", "input", "ts", "ctl"}
        Where the C finds the value: the held output, the inputs, the period, or a field of the
        controller's state.
    field : str or int, optional
        The index into the inputs ("input"), or the name of the state's field ("ctl").
    per_rule : bool, default False
        Whether that field holds one value per rule (``gamma`` also when the FMU shows one value).
    settable : bool, default True
        Whether a caller may set it (not u, not Theta-hat).
    first : int, default 0
        Its first value reference (FMI 2.0) or its value reference (FMI 3.0).
    """

    name: str
    count: int
    array: bool
    causality: str
    variability: str
    initial: str | None
    start: list | None
    description: str
    access: str
    field: str | int | None = None
    per_rule: bool = False
    settable: bool = True
    first: int = 0

    def names(self):
        """The FMI 2.0 names of the elements.

        Returns
        -------
        list of str
            ``name[1]`` .. ``name[count]`` for an array, else ``[name]``.
        """
        return [f"{self.name}[{i + 1}]" for i in range(self.count)] if self.array else [self.name]


def state_names(built, n) -> list[str]:
    """Descriptions of the tracked states x1 .. xn: the plant's state names and units.

    Parameters
    ----------
    built : BuiltExperiment
        The experiment's built objects.
    n : int
        The number of tracked states.

    Returns
    -------
    list of str
        "name (unit)" of each tracked state.
    """
    pb = built.plant
    out = []
    for j in range(n):
        i = pb.tracked[j]
        un = pb.state_units[i] if i < len(pb.state_units) else ""
        out.append(f"{pb.state_names[i]} ({un})" if un else pb.state_names[i])
    return out


def variables(n, ts, inputs, names, c, fmi, estimates=False) -> list[Variable]:
    """The FMU's variables in value-reference order.

    Parameters
    ----------
    n : int
        The controller's number of inputs (tracked states).
    ts : float
        The control period.
    inputs : {"state", "error", "position"}
        What the real inputs are.
    names : list of str
        Descriptions of the tracked states (`state_names`).
    c : AdaptiveFuzzyController
        The controller (its b_hat, gamma, modification and Theta-hat(0) are the start values).
    fmi : {"2", "3"}
        The FMI version (it numbers the value references).
    estimates : bool
        Whether the controller estimates e_2 .. e_n (its inputs beyond the first are not read).

    Returns
    -------
    list of Variable
        The variables, each with its first value reference.
    """
    ordinal = lambda i: "the reference" if i == 0 else f"derivative {i} of the reference"  # noqa: E731
    unread = lambda j: " (not read: the controller estimates it)" if estimates and j > 0 else ""  # noqa: E731
    n_rules = int(c.fls.n_rules)
    b = [Variable("u", 1, False, "output", "discrete", "calculated", None,
                  "control input u of the last controller period (held between periods)", "u", settable=False)]
    if inputs in ("state", "position"):
        m = n if inputs == "state" else 1
        for j in range(m):
            b.append(Variable(f"x{j + 1}", 1, False, "input", "continuous", None, [0.0],
                              f"measured tracked state {j + 1}: {names[j]}{unread(j)}", "input", j))
        for j in range(m):
            b.append(Variable(f"xref{j + 1}", 1, False, "input", "continuous", None, [0.0],
                              f"reference on x{j + 1}: {ordinal(j)}{unread(j)}", "input", m + j))
    else:
        for j in range(n):
            b.append(Variable(f"e{j + 1}", 1, False, "input", "continuous", None, [0.0],
                              f"tracking error e{j + 1} = x{j + 1} - xref{j + 1}{unread(j)}", "input", j))
    b.append(Variable("Ts", 1, False, "parameter", "fixed", "exact", [ts],
                      "controller period (s): one adaptation step every Ts", "ts"))
    b.append(Variable("b_hat", 1, False, "parameter", "tunable", "exact", [float(c.b_hat)], _DESCRIPTIONS["b_hat"],
                      "ctl", "b_hat"))
    gamma = np.asarray(c.gamma, dtype=float)
    if np.all(gamma == gamma[0]):
        b.append(Variable("gamma", 1, False, "parameter", "tunable", "exact", [float(gamma[0])], _DESCRIPTIONS["gamma"],
                          "ctl", "gamma", per_rule=True))
    else:
        b.append(Variable("gamma", n_rules, True, "parameter", "tunable", "exact", gamma.tolist(),
                          "adaptation gain Gamma (eq. 16) of each rule", "ctl", "gamma", per_rule=True))
    kind, settings = c.modification.kind, dict(c.modification.settings)
    for m in TUNABLE[kind]:
        per = m in PER_RULE
        vals = np.asarray(settings[m], dtype=float).ravel().tolist()
        if not np.all(np.isfinite(vals)):
            continue  # an infinite box bound stays as exported (no finite start value to give)
        b.append(Variable(m, n_rules if per else 1, per, "parameter", "tunable", "exact", vals, _DESCRIPTIONS[m],
                          "ctl", m, per_rule=per))
    b.append(Variable("theta", n_rules, True, "local", "discrete", "exact", np.asarray(c.theta0, dtype=float).tolist(),
                      "Theta-hat: consequent of each rule (C order of the set indices, input 1 slowest)", "ctl", "theta",
                      per_rule=True, settable=False))
    vr = 0
    for blk in b:
        blk.first = vr
        vr += blk.count if fmi == "2" else 1
    return b
