"""Random robots built from the built-in modules, for property tests."""

from __future__ import annotations

from typing import Any

from hypothesis import strategies as st

from acdm.io.robot_file import load_description
from acdm.robot import Robot

TYPES = {"R": ("Type1", "Type2", "Type3"), "D": ("Linear150", "Linear300"), "L": ("Link100",)}


@st.composite
def robot_mappings(draw: st.DrawFn, max_modules: int = 8) -> dict[str, Any]:
    """A robot file (as a mapping) of 1..max_modules built-in modules with random
    surface codes, with some neighbouring joints grouped into multi-DOF joints (×)."""
    n = draw(st.integers(1, max_modules))
    kinds = draw(st.lists(st.sampled_from("RRRDL"), min_size=n, max_size=n))
    if all(k == "L" for k in kinds):
        kinds[0] = "R"
    modules: dict[str, Any] = {}
    terms = []
    for i, kind in enumerate(kinds, start=1):
        surface = draw(st.one_of(st.none(), st.integers(1, 5)))
        name = f"{kind}{i}"
        modules[name] = {"type": draw(st.sampled_from(TYPES[kind]))}
        terms.append((kind, f"{name}" if surface is None else f"{name}_{surface}"))
    items: list[str] = []
    k = 0
    while k < len(terms):
        group = [terms[k][1]]
        while (k + 1 < len(terms) and terms[k][0] != "L" and terms[k + 1][0] != "L"
               and draw(st.booleans()) and draw(st.booleans())):
            k += 1
            group.append(terms[k][1])
        items.append(group[0] if len(group) == 1 else "(" + " × ".join(group) + ")")
        k += 1
    data: dict[str, Any] = {"name": "random", "expression": " · ".join(items), "modules": modules}
    if draw(st.booleans()):
        data["tool"] = {"xyz": [0, 0, draw(st.integers(0, 200))],
                        "rpy": [0, draw(st.sampled_from(["0", "pi/2", "pi/3"])), 0]}
    if draw(st.booleans()):
        data["base"] = {"xyz": [draw(st.integers(-500, 500)), 0, 100],
                        "rpy": [draw(st.sampled_from(["0", "pi/4", "-pi/2"])), 0, 0]}
    return data


def robot(data: dict[str, Any]) -> Robot:
    """Load a robot mapping."""
    return Robot(load_description(data))
