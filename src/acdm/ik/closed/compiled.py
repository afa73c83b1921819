"""The closed forms run as compiled code (:mod:`acdm.ik.kernels.closed_kernel`).

:func:`compiled_all` gives the same :class:`~acdm.ik.closed.solutions.IKSolutions` as the
numpy path of :func:`acdm.ik.closed.every.ikine_all` (the same solutions in the same
order and flags; values equal to rounding), or ``None`` when it does not apply: numba
not the active backend (:mod:`acdm.kinematics.kernels.backend`; the one-shot commands
of the CLI use numpy, :mod:`acdm.cli.kernel_notice`), or a family without a kernel.
The kernels belong to the warm-up group :data:`acdm.ik.kernels.CLOSED_GROUP`; they
are compiled by ``acdm warm-up`` or, the first time they are used, once (saying so).

What a chain's kernel reads is packed once per end effector into one array
(:class:`ClosedCall`, cached on the :class:`~acdm.ik.context.IKContext`), so that a call
costs a dictionary lookup, the compiled call and the result's arrays.
:func:`compiled_batch` solves many targets, threads sharing them.
:class:`ClosedSolver` is the low-level call: the angle sets alone (IK-Geo's answer)
into an array the caller keeps.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.errors import ModelError
from acdm.ik.closed.quartic_families import NEAR
from acdm.ik.closed.screws import ScrewChain
from acdm.ik.closed.solutions import IKSolutions, solutions
from acdm.ik.closed.subproblems import REL_TOL
from acdm.ik.context import BranchContext, IKContext
from acdm.kinematics.compiled import compiled_model
from acdm.kinematics.kernels import backend
from acdm.kinematics.kernels.threads import run_chunks

__all__ = ["BATCH_ROWS", "HEADER", "ClosedCall", "ClosedSolver", "active", "closed_call",
           "compiled_all", "compiled_batch", "compiled_solver", "too_many_turns"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Where the branch's columns start in a call's data (:mod:`acdm.ik.kernels.closed_kernel`).
HEADER = 60
#: Rows kept per target in a batch (a target with more is solved again on its own).
BATCH_ROWS = 16
#: :data:`acdm.ik.kernels.closed_kernel.POLISH` (the kernels are imported only when used).
POLISH = -5
#: Targets per thread chunk of a batch (threads share batches of at least two chunks).
CHUNK = 64


@dataclass(frozen=True, eq=False)
class ClosedCall:
    """One chain's packed data (:mod:`acdm.ik.kernels.closed_kernel`) and the most rows
    one target can give (8 angle sets × the whole-turn variants the ranges allow).

    Attributes:
        data: The kernel's ``data``.
        rows: Rows of the output (8 × the whole-turn variants of the widest ranges,
            at most 8 × ``max_turns``).
        family: The chain's family.
        dof: The robot's DOF.
        zeros: ``(dof,)`` zeros, the ``q0`` of a call without one (never written).
    """

    data: Array
    rows: int
    family: str
    dof: int
    zeros: Array


def active() -> bool:
    """Whether the compiled kernels are the active backend."""
    K = backend.ACTIVE[0] if backend.ACTIVE else backend.active()
    return K.name == "numba"


def too_many_turns(count: int, most: int) -> ModelError:
    """The error of an angle set with ``count`` whole-turn variants (as the numpy path)."""
    return ModelError(f"joint ranges allow {count} whole-turn variants of one solution "
                      f"(more than {most}); narrow the ranges")


def closed_call(ik: IKContext, b: BranchContext, s: ScrewChain, family: str, reverse: bool,
                code: int, max_turns: int) -> ClosedCall:
    """The packed call of ``b``'s chain (cached on ``ik``)."""
    key = ("closed kernel", b.end_effector)
    found: ClosedCall | None = ik.prepared.get(key)
    if found is not None:
        return found
    joints = np.array(b.joints, dtype=np.float64)
    revolute = ik.revolute[list(b.joints)].astype(np.float64)
    fparams = compiled_model(ik.model).branch(b.end_effector)
    assert fparams is not None
    width = np.where(revolute > 0, np.floor((b.upper - b.lower) / (2 * np.pi) + 2e-12) + 1,
                     1)
    rows = int(8 * min(float(np.prod(np.minimum(width, max_turns))), max_turns))
    head = [code, float(reverse), ik.dof, len(b.joints), b.length_scale, REL_TOL,
            max_turns, rows]
    data = np.concatenate([head, s.axes.reshape(-1), s.points.reshape(-1),
                           s.M.reshape(-1), joints, revolute, b.lower, b.upper,
                           fparams.params, [NEAR * s.length_scale]]).astype(np.float64)
    call = ClosedCall(np.ascontiguousarray(data), rows, family, ik.dof, np.zeros(ik.dof))
    ik.prepared[key] = call
    return call


_KERNELS: list[Any] = []


def _kernels() -> Any:
    if not _KERNELS:
        from acdm.ik.kernels import CLOSED_GROUP
        from acdm.kinematics.kernels import warm

        warm.load(CLOSED_GROUP)  # compiles once (saying so), else loads from numba's cache
        from acdm.ik.kernels import closed_kernel

        _KERNELS.append(closed_kernel)
    return _KERNELS[0]


def compiled_all(call: ClosedCall, T: Any, q0: Any, tol: float) -> IKSolutions | None:
    """Every solution of ``T`` ``(4, 4)`` from ``q0`` ``(dof,)`` by the compiled kernel;
    ``None`` for arguments the kernel does not take (not float64 C-ordered arrays, a
    ``T`` or ``q0`` of the wrong shape or not finite: the caller checks them) and for a
    target the numpy path must solve (a quartic family's candidate to polish,
    :data:`acdm.ik.kernels.closed_kernel.POLISH`).

    Raises:
        ModelError: an angle set with more whole-turn variants than allowed.
    """
    try:
        m, q, err, bits = _kernels().closed_all(call.data, T, q0, tol)
    except TypeError:
        return None
    if m < 0:
        if m < -call.data[6]:
            raise too_many_turns(-m, int(call.data[6]))
        return None
    return solutions(q, bits[0], bits[1], err[0], err[1], call.family, "closed form", tol)


@dataclass(frozen=True, eq=False)
class ClosedSolver:
    """The compiled closed form of one chain at its lowest level (from
    :func:`acdm.ik.closed.every.closed_solver`): every angle set of a target in
    ``(−π, π]``, least-squares ones of an unreachable target included, written into an
    array the caller allocated once — no ranges, no check by forward kinematics, no
    order, no result object (what IK-Geo's ``get_ik`` returns; ``ikine_all`` adds the
    rest). Rows: the chain's ``n`` angles (rad, chain order), then the flags as a float
    (bit 0 every subproblem exact, bit 1 an angle free).

    Attributes:
        call: The chain's packed data.
        kernel: :func:`acdm.ik.kernels.closed_kernel.closed_into`.

    >>> import acdm
    >>> from acdm.ik.closed.every import closed_solver
    >>> robot = acdm.load("examples/spherical-wrist-6dof.yaml")
    >>> solver = closed_solver(robot)
    >>> out = solver.buffer()
    >>> m = solver.solve_into(robot.fkine([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]), out)
    >>> m, bool(np.abs(out[:m, :6] - [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]).max(axis=1).min() < 1e-9)
    (8, True)
    """

    call: ClosedCall
    kernel: Any

    def __post_init__(self) -> None:
        # solve_into as a closure on the instance (it shadows the method below, which
        # says what it does): no bound method to make and no attributes to look up
        # per call, about 0.1 µs of a call of 2–3 µs (issue 27)
        kernel, data, zeros, error = self.kernel, self.call.data, self.call.zeros, self._error

        def solve_into(T: Array, out: Array, q0: Array | None = None) -> int:
            m: int = kernel(data, T, zeros if q0 is None else q0, out)
            if m < 0:
                raise error(m)
            return m

        solve_into.__doc__ = ClosedSolver.solve_into.__doc__
        object.__setattr__(self, "solve_into", solve_into)

    def _error(self, m: int) -> ModelError:
        what = {-2: "T must be a finite (4, 4) pose",
                -3: f"q0 must be {self.call.dof} finite joint values",
                -4: f"out must be at least (8, {int(self.call.data[3]) + 1})"}[m]
        return ModelError(what)

    def buffer(self) -> Array:
        """A new ``(8, n + 1)`` output array."""
        return np.empty((8, int(self.call.data[3]) + 1))

    def solve_into(self, T: Array, out: Array, q0: Array | None = None) -> int:
        """The angle sets of the target ``T`` ``(4, 4)`` (length unit) into ``out``
        (:meth:`buffer`); ``q0`` ``(dof,)``: the values of free angles (``None``: zeros).
        Returns how many rows were written (at most 8).

        Raises:
            TypeError: ``T``, ``out`` or ``q0`` not float64 C-ordered arrays (not converted:
                this call is for loops that keep their arrays).
            ModelError: ``T`` not a finite ``(4, 4)``, ``q0`` not ``dof`` finite values,
                ``out`` smaller than ``(8, n + 1)``.
        """
        m: int = self.kernel(self.call.data, T, self.call.zeros if q0 is None else q0, out)
        if m < 0:
            raise self._error(m)
        return m


def compiled_solver(call: ClosedCall) -> ClosedSolver:
    """The :class:`ClosedSolver` of ``call`` (loads the kernels)."""
    return ClosedSolver(call, _kernels().closed_into)


def compiled_batch(call: ClosedCall, T: Array, q0: Array, tol: float,
                   threads: int | None = None) -> list[IKSolutions | None]:
    """:func:`compiled_all` of each of ``T`` ``(N, 4, 4)`` from ``q0`` ``(N, dof)``,
    threads sharing the batch (:func:`acdm.kinematics.kernels.threads.run_chunks`);
    ``None`` where the numpy path must solve the target."""
    N = T.shape[0]
    rows = min(call.rows, BATCH_ROWS)
    out = np.empty((N, rows, call.dof + 2))
    flags = np.empty((N, rows), dtype=np.int64)
    counts = np.empty(N, dtype=np.int64)
    batch = _kernels().closed_batch

    def part(a: int, b: int) -> bool:
        return bool(batch(call.data, T[a:b], q0[a:b], tol, out[a:b], flags[a:b],
                          counts[a:b]))

    run_chunks(part, N, CHUNK, 1 if N < 2 * CHUNK else threads)
    found: list[IKSolutions | None] = []
    exact, singular = (flags & 1) == 1, (flags & 2) == 2
    dof = call.dof
    for i in range(N):
        m = int(counts[i])
        if m == -1 or m == POLISH:  # more rows than a batch keeps: on its own
            found.append(compiled_all(call, T[i], q0[i], tol))
            continue
        if m < 0:
            raise too_many_turns(-m, int(call.data[6]))
        block = out[i, :m]  # views of the batch's arrays, one block per target
        found.append(solutions(block[:, :dof], exact[i, :m], singular[i, :m], block[:, dof],
                               block[:, dof + 1], call.family, "closed form", tol))
    return found
