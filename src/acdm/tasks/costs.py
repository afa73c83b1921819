"""CoBRA cost functions of a judged solution: Timor 1.1.1's ``CostFunctions``, computed
by :mod:`acdm.motion.costs` (one implementation of the definitions and of the cost
strings, ``"cyc"``, ``"mechEnergy_0.5"``, ``"cyc,qDist_2"``; ``""`` costs 0) on the
samples of a :class:`~acdm.tasks.motion.Motion`: its link-side torques (task gravity)
and its drive torques (rotor inertia and friction, Timor's model). Every cost is
computed whether or not the solution is valid.
"""

from __future__ import annotations

from acdm.errors import ParseError, TaskFileError, quote
from acdm.motion.costs import COSTS, CostFunction, MotionSamples, parse_cost
from acdm.tasks.motion import Motion

__all__ = ["COSTS", "cost", "parse_cost_function"]


def parse_cost_function(descriptor: str) -> CostFunction:
    """The cost function of a CoBRA descriptor.

    >>> [(t.name, t.weight) for t in parse_cost_function("cyc,qDist_0.5").terms]
    [('cyc', 1.0), ('qDist', 0.5)]

    Raises:
        TaskFileError: An unknown name or a weight that is not a number (key path
            ``costFunction``).
    """
    try:
        return parse_cost(descriptor)
    except ParseError as exc:
        raise TaskFileError(f"cost function {quote(descriptor)}: {exc.message}",
                            key_path=("costFunction",)) from None


def _mass(motion: Motion) -> float:
    return float(sum(b.mass.mass_kg for inst in motion.robot.description.instances
                     if inst.module_type is not None for b in inst.module_type.bodies
                     if b.mass is not None))


def cost(descriptor: str, motion: Motion, achieved: int, goals: int) -> float:
    """The value of ``descriptor`` for ``motion`` with ``achieved`` of ``goals`` goals
    achieved."""
    function = parse_cost_function(descriptor)
    if not function.terms:
        return 0.0
    names = {term.name for term in function.terms}
    samples = MotionSamples(
        t=motion.t, q=motion.q, dq=motion.dq,
        tau_link=motion.link_torques() if "linkMechEnergy" in names else None,
        tau_drive=motion.torques if names & {"mechEnergy", "effort"} else None,
        mass=_mass(motion), joints=motion.robot.dof,
        modules=len(motion.robot.description.instances), goals_fulfilled=achieved,
        goals=goals)
    return function.evaluate(samples)
