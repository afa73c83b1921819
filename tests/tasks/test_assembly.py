"""CoBRA assemblies as acdm robots: module IDs to types, connections to an expression;
what acdm cannot build is refused with the key path in the solution."""

from __future__ import annotations

import numpy as np
import pytest

from acdm.errors import TaskFileError
from acdm.tasks.assembly import assembly_expression, build_robot, load_module_set
from acdm.tasks.solution import Assembly
from tests.tasks.conftest import IMPROV

ARM = ("1", "21", "4", "22", "5", "23", "101")
CHAIN = ((0, "base_out", 1, "21_proximal_connector"),
         (2, "4_proximal_connector", 1, "21_distal_connector"),  # either order
         (2, "4_distal_connector", 3, "22_proximal_connector"),
         (3, "22_distal_connector", 4, "5_proximal_connector"),
         (4, "5_distal_connector", 5, "23_proximal_connector"),
         (5, "23_distal_connector", 6, "101_proximal_connector"))


def test_ids_connections_and_the_expression() -> None:
    modules = load_module_set(IMPROV)
    plain, bindings = assembly_expression(Assembly("IMPROV", ARM), modules)
    assert plain == "L1 · N2 · L3 · N4 · L5 · N6 · L7_1"  # the tool on its eef connector
    assert bindings == {"L1": "base", "N2": "PB21", "L3": "L1", "N4": "PB22", "L5": "L2",
                        "N6": "PB23", "L7": "L11"}
    wired, _ = assembly_expression(Assembly("IMPROV", ARM, CHAIN, ((0, "base", 0),)), modules)
    assert wired == "L1_1 · N2_1 · L3_1 · N4_1 · L5_1 · N6_1 · L7_1"
    a = build_robot(Assembly("IMPROV", ARM), modules)
    b = build_robot(Assembly("IMPROV", ARM, CHAIN), modules)
    q = np.array([0.3, 0.5, -0.2, 1.0, 0.4, -0.7])
    assert a.units.length == "m" and a.dof == 6
    assert np.allclose(a.fkine(q), b.fkine(q), atol=1e-12)
    # the same tool pose as Timor's (the IMPROV arm at this q; tools/ computed it)
    assert np.allclose(a.fkine(q)[:3, 3], (0.418499, 0.080476, 0.758778), atol=1e-6)


@pytest.mark.parametrize(("assembly", "key_path", "words"), [
    (Assembly("IMPROV", ("1", "21", "77")), ("moduleOrder", 2), "module '77'"),
    (Assembly("IMPROV", ARM, CHAIN[:3]), ("moduleConnection",), "one chain"),
    (Assembly("IMPROV", ARM, (*CHAIN[:5], (5, "23_distal_connector", 6, "nope"))),
     ("moduleConnection", 5), "mount connector"),
    (Assembly("IMPROV", ARM, (*CHAIN, (1, "21_distal_connector", 4, "5_proximal_connector"))),
     ("moduleConnection", 6), "branching"),
    (Assembly("IMPROV", ARM, CHAIN, ((0, "base_out", 0),)), ("baseConnection", 0), "mount"),
    (Assembly("IMPROV", ARM, CHAIN, ((0, "base", 0), (1, "x", 1))), ("baseConnection",),
     "several bases"),
    (Assembly("IMPROV", ("1", "101", "21")), ("moduleOrder",), "cannot carry"),
])
def test_what_acdm_cannot_build(assembly: Assembly, key_path: tuple[object, ...],
                                words: str) -> None:
    with pytest.raises(TaskFileError) as info:
        build_robot(assembly, load_module_set(IMPROV))
    assert info.value.key_path == key_path, info.value
    assert words in info.value.message, info.value
