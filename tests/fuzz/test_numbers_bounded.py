"""Issue 29 items 6, 7, 12: numbers beyond a float, inputs beyond the documented 1e30
limit and long arguments are located errors — never a traceback, a NaN, or the whole
argument echoed."""

from __future__ import annotations

import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

import acdm
from acdm.catalog import load_catalog
from acdm.dynamics.bodies import Payload
from acdm.errors import AcdmError, ModelError
from acdm.io.dh_import import read_dh_table
from tests.cli.conftest import run_cli

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
PAPER = str(EXAMPLES / "paper-6dof.yaml")


@pytest.fixture(scope="module")
def robot() -> acdm.Robot:
    loaded = acdm.load(PAPER)
    assert isinstance(loaded, acdm.Robot)
    return loaded


@pytest.mark.parametrize("method", ["fkine", "fkine_all", "jacob0", "jacobe", "gravload"])
def test_joint_values_beyond_a_float_are_model_errors(robot: acdm.Robot, method: str) -> None:
    with pytest.raises(ModelError, match="too large") as info:
        getattr(robot, method)([10**400] * 6)
    assert len(str(info.value)) < 200


@pytest.mark.parametrize("gravity", [(1e308, 0, 0), (0, 0, -1e31), (10**400, 0, 0)])
def test_gravity_beyond_the_input_limit_is_refused(robot: acdm.Robot,
                                                   gravity: tuple[float, ...]) -> None:
    with pytest.raises(ModelError, match="at most 1e"):
        robot.gravload(np.zeros(6), gravity=gravity)


def test_gravity_and_payload_at_the_limit_give_finite_torques(robot: acdm.Robot) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        tau = robot.gravload(np.full(6, 0.5), payload=Payload(1e30, (1e30, 0, 0)),
                             gravity=(1e30, 0, -1e30))
    assert np.isfinite(tau).all() and np.abs(tau).max() > 1e30


@pytest.mark.parametrize("args", [(1e308,), (-1.0,), (float("nan"),), (1.0, (1e31, 0, 0)),
                                  ("x" * 500,)])
def test_payloads_outside_the_limits_are_refused(args: tuple[object, ...]) -> None:
    with pytest.raises(ModelError, match="payload") as info:
        Payload(*args)  # type: ignore[arg-type]
    assert len(str(info.value)) < 300


def test_cli_torque_refuses_a_huge_payload_instead_of_printing_nan() -> None:
    run = run_cli("torque", PAPER, "--q", "0 .5 .5 0 0 0", "--payload", "1e308")
    assert run.code == 2 and "nan" not in (run.out + run.err).lower()
    assert "payload mass" in run.err and "1e+30" in run.err


@pytest.mark.parametrize("q", ["1 " * 6000, "x1 " * 6000, "1" * 400 + " 0 0 0 0 0"])
def test_cli_q_errors_quote_an_excerpt(q: str) -> None:
    run = run_cli("fk", PAPER, "--q", q)
    assert run.code == 2 and len(run.err) < 400, run.err[:500]


@pytest.mark.parametrize("read", [
    lambda: load_catalog("units: {length: " + "x" * 5000 + "}\nmodules: {}\n"),
    lambda: read_dh_table("t.csv", text="alpha,a,d,theta,kind\n0,0,0,0," + "Q" * 5000 + "\n"),
    lambda: read_dh_table("t.csv", text="alpha,a,d,theta,kind\n0,0," + "9" * 5000 + ",0,R\n"),
])
def test_reader_errors_quote_an_excerpt(read: Callable[[], object]) -> None:
    with pytest.raises(AcdmError) as info:
        read()
    assert len(str(info.value)) < 400, str(info.value)[:600]
