"""Task costs of a sampled motion, and CoBRA/Timor cost strings.

The costs are those of Timor (timor-python 1.1.1, ``timor.task.CostFunctions``), with
the same definitions, so that a solution's cost here equals Timor's for the same samples
(``t`` from 0, ``N`` samples):

========================  ==================================================================
``cyc``                   cycle time, s: ``t[N-1]``
``mechEnergy``            mechanical energy, J: ``Σ_{i<N-1} |τ_i · q̇_i| (t_{i+1} − t_i)`` with
                          the *drive* torques (links, rotor inertia and friction:
                          :func:`acdm.motion.drives.drive_torques`). Note ``|Σ_j τ_ij q̇_ij|``:
                          the power of all joints together, not ``Σ_j |τ_ij q̇_ij|`` —
                          a joint braking while another drives offsets it.
``linkMechEnergy``        the same with the link-side torques (acdm's RNEA, gravity
                          included: what :func:`acdm.dynamics.rne` returns)
``qDist``                 joint distance: ``Σ_i Σ_j |q_{i+1,j} − q_{i,j}|`` (rad and length
                          units mixed, as in Timor)
``effort``                ``Σ_i Σ_j |τ_ij| · (t_1 − t_0)`` (drive torques)
``mass``                  the robot's mass, kg
``numJ``                  the number of joints
``fulfillN``, ``fulfillP``  goals fulfilled (number, fraction): given by who judged the goals
``numModules``            the number of modules (acdm's own; Timor has none)
========================  ==================================================================

A cost string is Timor's ``name[_weight](,name[_weight])*`` (``"cyc_0.5,qDist"``: half the
cycle time plus the joint distance; weight 1 when none is given), or a weighted sum
``"0.5*cyc + qDist - 2*numJ"``; names may also be spelled ``cycleTime``,
``mechanicalEnergy``, ``jointDistance``, ``numberOfModules``. Both are read by a small
tokenizer here, never evaluated.

>>> cost = parse_cost("0.5*cycleTime + qDist")
>>> cost.descriptor()
'cyc_0.5,qDist'
>>> import numpy as np
>>> m = MotionSamples(t=np.array([0.0, 1.0, 2.0]), q=np.array([[0.0], [1.0], [0.5]]))
>>> cost.evaluate(m)
2.5
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.errors import ModelError, ParseError

__all__ = ["ALIASES", "COSTS", "CostFunction", "CostTerm", "MotionSamples", "cycle_time",
           "effort", "joint_distance", "mechanical_energy", "parse_cost"]

F64 = NDArray[np.float64]

#: Every cost by its Timor abbreviation, with what it measures.
COSTS: dict[str, str] = {
    "cyc": "cycle time, s",
    "mechEnergy": "mechanical energy of the drives (rotor inertia and friction included), J",
    "linkMechEnergy": "mechanical energy of the link-side torques, J",
    "qDist": "joint distance (rad and length units added)",
    "effort": "torque integral Σ|τ|·dt with the drive torques",
    "mass": "robot mass, kg",
    "numJ": "number of joints",
    "fulfillN": "number of goals fulfilled",
    "fulfillP": "fraction of goals fulfilled",
    "numModules": "number of modules (acdm's own, not Timor's)",
}
#: Longer spellings accepted for some names.
ALIASES: dict[str, str] = {"cycleTime": "cyc", "mechanicalEnergy": "mechEnergy",
                           "linkSideMechanicalEnergy": "linkMechEnergy",
                           "jointDistance": "qDist", "numberOfModules": "numModules",
                           "numJoints": "numJ", "robotMass": "mass"}


def cycle_time(t: F64) -> float:
    """The last sample's time, s (Timor's ``CycleTime``)."""
    return float(np.asarray(t, dtype=np.float64)[-1])


def mechanical_energy(t: F64, dq: F64, tau: F64) -> float:
    """``Σ_{i<N-1} |τ_i · q̇_i| (t_{i+1} − t_i)``, J (Timor's ``get_power`` summed).

    >>> mechanical_energy(np.array([0.0, 0.5, 1.0]), np.array([[1.0, 1.0]] * 3),
    ...                   np.array([[2.0, -1.0]] * 3))
    1.0
    """
    tt, v, f = (np.asarray(a, dtype=np.float64) for a in (t, dq, tau))
    power = np.abs(np.einsum("ij,ij->i", f, v))
    return float(np.sum(power[:-1] * np.diff(tt)))


def joint_distance(q: F64) -> float:
    """``Σ |q_{i+1} − q_i|`` over samples and joints (Timor's ``QDist``)."""
    return float(np.sum(np.abs(np.diff(np.asarray(q, dtype=np.float64), axis=0))))


def effort(t: F64, tau: F64) -> float:
    """``Σ |τ| · (t_1 − t_0)`` (Timor's ``Effort``: the first time step for all)."""
    tt = np.asarray(t, dtype=np.float64)
    return float(np.sum(np.abs(np.asarray(tau, dtype=np.float64))) * (tt[1] - tt[0]))


@dataclass(frozen=True, eq=False)
class MotionSamples:
    """What a cost may need of a solution (``N`` samples; ``None`` where not known).

    Attributes:
        t: ``(N,)`` times, s; ``q``, ``dq``: ``(N, dof)`` joint values and speeds.
        tau_link: ``(N, dof)`` link-side torques (acdm's RNEA).
        tau_drive: ``(N, dof)`` drive torques (:func:`acdm.motion.drives.drive_torques`).
        mass: Robot mass, kg. joints: number of joints. modules: number of modules.
        goals_fulfilled: Goals the solution fulfils, of ``goals``.
    """

    t: F64
    q: F64
    dq: F64 | None = None
    tau_link: F64 | None = None
    tau_drive: F64 | None = None
    mass: float | None = None
    joints: int | None = None
    modules: int | None = None
    goals_fulfilled: int | None = None
    goals: int | None = None


def _need(value: object, name: str, what: str) -> object:
    if value is None:
        raise ModelError(f"the cost {name!r} needs {what}, which was not given")
    return value


def _value(name: str, m: MotionSamples) -> float:
    if name == "cyc":
        return cycle_time(m.t)
    if name == "qDist":
        return joint_distance(m.q)
    if name in ("mechEnergy", "linkMechEnergy", "effort"):
        field = "tau_link" if name == "linkMechEnergy" else "tau_drive"
        tau = _need(getattr(m, field), name, f"the torques {field}")
        if name == "effort":
            return effort(m.t, tau)  # type: ignore[arg-type]
        return mechanical_energy(m.t, _need(m.dq, name, "the joint speeds dq"),  # type: ignore[arg-type]
                                 tau)  # type: ignore[arg-type]
    if name == "fulfillN":
        return float(_need(m.goals_fulfilled, name, "the goals fulfilled"))  # type: ignore[arg-type]
    if name == "fulfillP":
        done = _need(m.goals_fulfilled, name, "the goals fulfilled")
        total = _need(m.goals, name, "the number of goals")
        return float(done) / float(total)  # type: ignore[arg-type]
    field, what = {"mass": ("mass", "the robot's mass"), "numJ": ("joints", "the joints"),
                   "numModules": ("modules", "the number of modules")}[name]
    return float(_need(getattr(m, field), name, what))  # type: ignore[arg-type]


@dataclass(frozen=True)
class CostTerm:
    """One weighted cost: ``weight · value(name)``."""

    name: str
    weight: float = 1.0


@dataclass(frozen=True)
class CostFunction:
    """A weighted sum of costs (empty: 0)."""

    terms: tuple[CostTerm, ...]

    def values(self, motion: MotionSamples) -> dict[str, float]:
        """Each term's unweighted value."""
        return {term.name: _value(term.name, motion) for term in self.terms}

    def evaluate(self, motion: MotionSamples) -> float:
        """``Σ weight · value``."""
        return float(sum(term.weight * _value(term.name, motion) for term in self.terms))

    def descriptor(self) -> str:
        """Timor's string for it: ``name[_weight]`` sorted, joined by commas, the weight
        rounded to 4 decimals and left out when 1."""
        parts = []
        for term in self.terms:
            weight = round(term.weight, 4)
            parts.append(term.name if weight == 1.0 else f"{term.name}_{weight}")
        return ",".join(sorted(parts))


_TOKEN = re.compile(r"\s*(?:(?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)"
                    r"|(?P<name>[A-Za-z][A-Za-z0-9]*)|(?P<op>[-+*_,]))")


def _tokens(text: str) -> list[tuple[str, str, int]]:
    out, pos = [], 0
    while pos < len(text):
        if text[pos:].strip() == "":
            break
        match = _TOKEN.match(text, pos)
        if match is None or match.end() == pos:
            column = pos + len(text[pos:]) - len(text[pos:].lstrip()) + 1
            raise ParseError("unexpected character in the cost", source=text, line=1,
                             column=column, text=text[column - 1],
                             expected=("a cost name", "a number", "+", "-", "*", ",", "_"))
        kind = match.lastgroup or ""
        out.append((kind, match.group(kind), match.start(kind) + 1))
        pos = match.end()
    return out


def _name(text: str, token: tuple[str, str, int]) -> str:
    name = ALIASES.get(token[1], token[1])
    if name not in COSTS:
        raise ParseError(f"unknown cost {token[1]!r}", source=text, line=1, column=token[2],
                         text=token[1], expected=tuple(COSTS) + tuple(ALIASES))
    return name


def parse_cost(text: str) -> CostFunction:
    """Read a Timor cost string or a weighted sum (see the module's description).

    Raises:
        ParseError: An unknown name, a misplaced symbol or number (with its column).

    >>> parse_cost("cyc_2,mechEnergy").terms
    (CostTerm(name='cyc', weight=2.0), CostTerm(name='mechEnergy', weight=1.0))
    >>> parse_cost("").terms
    ()
    """
    if not isinstance(text, str):
        raise ModelError(f"a cost must be a string, got {type(text).__name__}")
    tokens = _tokens(text)
    terms: list[CostTerm] = []
    i = 0

    def fail(message: str, at: int, expected: tuple[str, ...]) -> ParseError:
        column = tokens[at][2] if at < len(tokens) else len(text) + 1
        shown = tokens[at][1] if at < len(tokens) else ""
        return ParseError(message, source=text, line=1, column=column, text=shown,
                          expected=expected)

    def take(kind: str, value: str | None = None) -> bool:
        nonlocal i
        if i < len(tokens) and tokens[i][0] == kind and value in (None, tokens[i][1]):
            i += 1
            return True
        return False

    while i < len(tokens):
        sign = 1.0
        if terms and not (take("op", ",") or take("op", "+")):
            if take("op", "-"):
                sign = -1.0
            else:
                raise fail("expected ',', '+' or '-' between costs", i, (",", "+", "-"))
        elif not terms and take("op", "-"):
            sign = -1.0
        weight = 1.0
        if take("number"):
            weight = float(tokens[i - 1][1])
            if not take("op", "*"):
                raise fail("expected '*' after a weight", i, ("*",))
        if not take("name"):
            raise fail("expected a cost name", i, tuple(COSTS))
        name = _name(text, tokens[i - 1])
        if take("op", "_") or take("op", "*"):
            negative = take("op", "-")
            if not take("number"):
                raise fail("expected a weight", i, ("a number",))
            weight *= float(tokens[i - 1][1]) * (-1.0 if negative else 1.0)
        if not math.isfinite(weight):
            raise fail("the weight must be finite", i - 1, ("a finite number",))
        terms.append(CostTerm(name, sign * weight))
    return CostFunction(tuple(terms))
