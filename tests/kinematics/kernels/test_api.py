"""The fast path keeps the public contract: shapes, conversions, errors, no recompiling."""

from __future__ import annotations

import gc
import subprocess
import sys

import numpy as np
import pytest

from acdm.errors import AcdmError, ModelError, NotSupportedError
from acdm.kinematics.chain import fk
from acdm.kinematics.compiled import CACHE, compiled_model
from acdm.kinematics.kernels import backend
from acdm.robot import Robot
from tests.kinematics.kernels.conftest import ROBOTS, assert_close, random_q

SERIAL = next(r for _, r in ROBOTS if len(r.end_effectors) == 1 and r.dof == 6)
TREE = next(r for _, r in ROBOTS if len(r.end_effectors) > 1)


def reference(r: Robot, q: np.ndarray) -> np.ndarray:
    return fk(r.model.chain(), np.asarray(q, dtype=float))


@pytest.mark.parametrize("convert", [
    lambda q: q.tolist(),
    lambda q: q.astype(np.float32),
    lambda q: np.repeat(q, 2)[::2],  # not contiguous
    lambda q: np.round(q * 10).astype(np.int64),
    lambda q: q.astype(">f8"),  # byte-swapped
])
def test_inputs_of_any_numeric_kind(convert: object, kernels: backend.Kernels) -> None:
    q = convert(random_q(SERIAL, 1, seed=5)[0])  # type: ignore[operator]
    assert_close(SERIAL.fkine(q), reference(SERIAL, q))
    assert SERIAL.jacob0(q).shape == (6, 6)


def test_batch_of_views_and_empty_batch(kernels: backend.Kernels) -> None:
    q = random_q(SERIAL, 40, seed=6)
    assert_close(SERIAL.fkine(q[::3]), reference(SERIAL, q[::3]))
    assert_close(SERIAL.fkine(np.asfortranarray(q)), reference(SERIAL, q))
    assert SERIAL.fkine(np.zeros((0, 6))).shape == (0, 4, 4)
    assert SERIAL.jacob0(np.zeros((0, 6))).shape == (0, 6, 6)


@pytest.mark.parametrize(("q", "message"), [
    ([0.0, 1.0], "expected 6 joint values, got 2"),
    (np.zeros((3, 5)), r"expected joint values of shape \(N, 6\), got shape \(3, 5\)"),
    (np.zeros((2, 2, 6)), "shape"),
    ([0, 0, 0, 0, 0, np.nan], r"joint values must be finite; q\[5\] is nan"),
    (np.array([[0.0] * 6, [0, 0, np.inf, 0, 0, 0]]), r"q\[1, 2\] is inf"),
    (["a"] * 6, "joint values must be real numbers"),
])
def test_bad_joint_values_give_the_reference_errors(q: object, message: str,
                                                    kernels: backend.Kernels) -> None:
    with pytest.raises(ModelError, match=message):
        SERIAL.fkine(q)  # type: ignore[arg-type]
    with pytest.raises(ModelError, match=message):
        SERIAL.jacob0(q)  # type: ignore[arg-type]


def test_end_effectors_of_a_tree() -> None:
    q = random_q(TREE, 3, seed=7)
    with pytest.raises(NotSupportedError, match="name one"):
        TREE.fkine(q)
    with pytest.raises(NotSupportedError, match="no end effector 'nope'"):
        TREE.jacob0(q, "nope")
    with pytest.raises(NotSupportedError, match="out of range"):
        TREE.fkine(q, 5)
    name = TREE.end_effectors[1]
    assert_close(TREE.fkine(q, name), TREE.fkine(q, 1))
    J = TREE.jacob0(q[0], name)
    off = [j for j in range(TREE.dof) if j not in TREE.model.joints(name)]
    assert off and np.all(J[:, off] == 0.0)


def test_no_compilation_per_call_or_per_robot() -> None:
    from acdm.kinematics.kernels import fk_kernel, jacobian_kernel

    kernels = [fk_kernel.fk_one, fk_kernel.fk_batch, jacobian_kernel.jac_one,
               jacobian_kernel.jac_batch]
    before = [len(k.signatures) for k in kernels]  # type: ignore[attr-defined]
    assert before == [1] * len(kernels)
    for _, r in ROBOTS:
        for ee in range(len(r.end_effectors)):
            q = random_q(r, 3, seed=8)
            r.fkine(q, ee), r.jacob0(q, ee), r.fkine(q[0], ee), r.jacob0(q[0], ee)
            r.fkine(q.astype(np.float32), ee), r.jacob0(q.tolist(), ee)
    assert [len(k.signatures) for k in kernels] == before  # type: ignore[attr-defined]
    with pytest.raises(TypeError):  # another type is refused, not compiled
        branch = compiled_model(SERIAL.model).branches[0]
        fk_kernel.fk_one(branch.params, branch.free, np.zeros(6, dtype=np.float32),
                         np.empty((4, 4)))


def test_arrays_are_built_once_and_released_with_the_model() -> None:
    r = Robot(SERIAL.description)
    model = r.model
    first = compiled_model(model)
    r.fkine(np.zeros(6))
    assert compiled_model(model) is first and CACHE[id(model)] is first
    assert not first.branches[0].consts.flags.writeable
    key = id(model)
    del r, model, first
    gc.collect()
    assert key not in CACHE


def test_selecting_kernels() -> None:
    assert backend.select("numpy").name == "numpy"
    try:
        assert backend.active().name == "numpy"
    finally:
        backend.select("auto")
    assert backend.active().name == ("numba" if backend.numba_available() else "numpy")
    with pytest.raises(AcdmError, match="unknown kernels 'fortran'"):
        backend.select("fortran")


def run_python(code: str, **env: str) -> str:
    import os

    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            env={**os.environ, **env}, check=True, timeout=120)
    return result.stdout.strip()


def test_import_acdm_imports_no_numba() -> None:
    code = ("import sys, acdm, acdm.robot, acdm.kinematics.forward, acdm.kinematics.evaluate; "
            "print('numba' in sys.modules)")
    assert run_python(code) == "False"


def test_environment_variable_forces_the_fallback() -> None:
    code = ("import numpy as np, acdm, sys; r = acdm.load('examples/paper-6dof.yaml'); "
            "r.fkine(np.zeros(6)); from acdm.kinematics.kernels import backend; "
            "print(backend.active().name, 'numba' in sys.modules)")
    assert run_python(code, ACDM_KERNELS="numpy") == "numpy False"


@pytest.mark.parametrize("name", ["numba", "numpy"])
def test_the_kernels_check_the_ranges_as_they_read_q(name: str) -> None:
    import warnings

    from acdm.errors import JointLimitError, JointLimitWarning
    from acdm.kinematics.kernels.numpy_kernels import fk_batch as np_fk_batch

    if name == "numba" and not backend.numba_available():
        pytest.skip("numba is not installed")
    K = backend.select(name)
    try:
        branch = compiled_model(SERIAL.model).branches[0]
        gate = SERIAL.range_check.gate("error")
        lo, hi = gate.bounds[:SERIAL.dof], gate.bounds[SERIAL.dof:]
        inside = (lo + hi) / 2
        out = np.empty((4, 4))
        assert K.fk_one(branch.params, gate.bounds, inside, out)
        for j in range(SERIAL.dof):  # each joint just past either end is refused
            for end, step in ((hi, 1e-6), (lo, -1e-6)):
                q = inside.copy()
                q[j] = end[j] + step
                assert not K.fk_one(branch.params, gate.bounds, q, out)
                assert K.fk_one(branch.params, branch.free, q, out)  # free: computed
        Q = np.tile(inside, (50, 1))
        Q[37, 2] = hi[2] + 1e-3
        T = np.empty((50, 4, 4))
        assert not K.fk_batch(branch.params, gate.bounds, Q, T)
        assert not np_fk_batch(branch.params, gate.bounds, Q, T)
        # through the robot: one warning for the batch, the same numbers as "ignore"
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            warned = SERIAL.fkine(Q)
        assert [w.category for w in caught] == [JointLimitWarning]
        assert "row 37" in str(caught[0].message) and caught[0].filename == __file__
        assert np.array_equal(warned, SERIAL.fkine(Q, check_limits="ignore"))
        with pytest.raises(JointLimitError, match="row 37"):
            SERIAL.jacob0(Q, check_limits="error")
        with pytest.raises(ModelError, match="too large"):
            SERIAL.fkine(np.full(SERIAL.dof, 1e31), check_limits="ignore")
    finally:
        backend.select("auto")
