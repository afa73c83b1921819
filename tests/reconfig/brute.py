"""A brute-force reconfiguration search, written independently of acdm.reconfig.

A state is the robot (trees of modules standing on the base) and the sub-assemblies set
aside on the bench; spare single modules are the inventory and are not part of the
state. Operations, as docs/reconfiguration.md defines them:

- detach: undo any connector, on the robot or on the bench (the one on the base too:
  the robot may be empty for a while); what lies beyond goes to the bench in one piece;
- attach: mount a bench piece or a spare module (any type of the pool) on a free
  surface of any module of the robot or the bench, or on the base when it is empty —
  a mount holds one module at a time;
- turn: move connectors to other surfaces of the same module (free between two
  surfaces of one symmetry class); the modules on one module may trade surfaces in
  one move (each costs its turn: the technician holds one while the other moves);
- swap: exchange any module for one of another type, its connectors kept.

The search ends when the robot is B and the bench is empty (leftovers taken apart).
"""

from __future__ import annotations

import heapq
import itertools
import re
from collections.abc import Iterator

# A node: (type, surface of the parent it is on (0 for a piece's root), children).
Node = tuple[str, int, tuple["Node", ...]]
State = tuple[tuple[Node, ...], tuple[Node, ...]]

KIND = {"Type2": "R", "Link100": "L"}
CODES = (1, 2, 3)
#: Symmetry classes of the surfaces (Type2 turns a full turn with its centre of mass on
#: its axis: its side faces 2 and 3 give the same mechanism; a link has no joint).
CLASSES = {"Type2": ({1}, {2, 3}), "Link100": ({1}, {2}, {3})}


def cls(parent_type: str, code: int) -> frozenset[int]:
    return frozenset(next(c for c in CLASSES[parent_type] if code in c))


def node(t: str, at: int, kids: tuple[Node, ...] | list[Node] = ()) -> Node:
    return (t, at, tuple(sorted(kids)))


def size(n: Node) -> int:
    return 1 + sum(size(k) for k in n[2])


def canonical(n: Node, parent: str | None = None) -> tuple[object, ...]:
    at = min(cls(parent, n[1])) if parent is not None else 0
    return (n[0], at, tuple(sorted(canonical(k, n[0]) for k in n[2])))


def paths(n: Node, prefix: tuple[int, ...] = ()) -> Iterator[tuple[int, ...]]:
    yield prefix
    for i, k in enumerate(n[2]):
        yield from paths(k, (*prefix, i))


def get(n: Node, path: tuple[int, ...]) -> Node:
    for i in path:
        n = n[2][i]
    return n


def put(n: Node, path: tuple[int, ...], new: Node | None) -> Node | None:
    """``n`` with the node at ``path`` replaced by ``new`` (``None``: removed)."""
    if not path:
        return new
    kids = list(n[2])
    child = put(kids[path[0]], path[1:], new)
    if child is None:
        del kids[path[0]]
    else:
        kids[path[0]] = child
    return node(n[0], n[1], kids)


def state(robot: list[Node], bench: list[Node]) -> State:
    return (tuple(sorted(robot)), tuple(sorted(p for p in bench if size(p) > 1)))


def moves(s: State, costs: dict[str, float], limit: int) -> Iterator[tuple[float, State]]:
    robot, bench = list(s[0]), list(s[1])
    places = [("robot", i) for i in range(len(robot))] + [("bench", i) for i in range(len(bench))]

    def trees(where: str) -> list[Node]:
        return robot if where == "robot" else bench

    for where, i in places:
        tree = trees(where)[i]
        for path in paths(tree):
            n = get(tree, path)
            # detach
            if path or where == "robot":
                rest = put(tree, path, None)
                r2, b2 = list(robot), list(bench)
                (r2 if where == "robot" else b2).pop(i)
                if rest is not None:
                    (r2 if where == "robot" else b2).append(rest)
                b2.append(node(n[0], 0, n[2]))
                yield costs["detach"], state(r2, b2)
            # turn: the modules on n move to other free surfaces, or trade surfaces
            kids = n[2]
            for codes in itertools.permutations(CODES, len(kids)):
                if all(code == k[1] for code, k in zip(codes, kids, strict=True)):
                    continue
                c = sum(0.0 if code in cls(n[0], k[1]) else costs["turn"]
                        for code, k in zip(codes, kids, strict=True) if code != k[1])
                r2, b2 = list(robot), list(bench)
                new = put(tree, path, node(n[0], n[1], [node(k[0], code, k[2]) for code, k
                                                       in zip(codes, kids, strict=True)]))
                assert new is not None
                (r2 if where == "robot" else b2)[i] = new
                yield c, state(r2, b2)
            # swap
            for t in KIND:
                if t != n[0]:
                    r2, b2 = list(robot), list(bench)
                    new = put(tree, path, node(t, n[1], n[2]))
                    assert new is not None
                    (r2 if where == "robot" else b2)[i] = new
                    yield costs["swap"], state(r2, b2)
    # attach: a bench piece or a spare module, on a module or on the base
    pieces = [("bench", k, p) for k, p in enumerate(bench)] + [
        ("spare", -1, node(t, 0)) for t in KIND]
    in_robot = sum(size(t) for t in robot)
    for src, k, piece in pieces:
        if in_robot + size(piece) > limit:
            continue
        b_rest = [p for j, p in enumerate(bench) if not (src == "bench" and j == k)]
        if not robot:
            yield costs["attach"], state([piece], b_rest)
        for where, i in places:
            if where == "bench" and src == "bench" and i == k:
                continue
            tree = trees(where)[i]
            for path in paths(tree):
                target = get(tree, path)
                for code in CODES:
                    if any(k[1] == code for k in target[2]):
                        continue  # taken
                    grown = node(target[0], target[1],
                                 [*target[2], node(piece[0], code, piece[2])])
                    new = put(tree, path, grown)
                    assert new is not None
                    r2 = list(robot)
                    b2 = list(b_rest)
                    if where == "robot":
                        r2[i] = new
                    else:
                        j = i - (1 if src == "bench" and k < i else 0)
                        b2[j] = new
                    yield costs["attach"], state(r2, b2)


class TooLarge(Exception):
    """The search visited more than its ``max_states``."""


def distance(a: Node, b: Node, costs: dict[str, float], *, cap: float, limit: int,
             max_states: int | None = None) -> float:
    """The cheapest cost from robot ``a`` to robot ``b`` (``inf`` if above ``cap``);
    raises :class:`TooLarge` after visiting ``max_states`` states (when given).

    Bidirectional Dijkstra: forward from A; backward from B with the reversed operations
    (the reverse of a detach is an attach, so the backward search swaps their costs). The
    two meet on equal states; free turns join robots that differ only within symmetry
    classes.
    """
    back = {**costs, "detach": costs["attach"], "attach": costs["detach"]}
    sides = [(state([a], []), costs), (state([b], []), back)]
    dist: list[dict[State, float]] = [{sides[0][0]: 0.0}, {sides[1][0]: 0.0}]
    tie = itertools.count()
    heaps = [[(0.0, next(tie), sides[0][0])], [(0.0, next(tie), sides[1][0])]]
    best = 0.0 if sides[0][0] == sides[1][0] else float("inf")
    while heaps[0] and heaps[1]:
        if heaps[0][0][0] + heaps[1][0][0] >= best - 1e-12:
            break
        if heaps[0][0][0] + heaps[1][0][0] > cap + 1e-9:
            break
        k = 0 if heaps[0][0][0] <= heaps[1][0][0] else 1
        d, _, s = heapq.heappop(heaps[k])
        if d > dist[k].get(s, float("inf")):
            continue
        if max_states is not None and len(dist[0]) + len(dist[1]) > max_states:
            raise TooLarge(len(dist[0]) + len(dist[1]))
        for c, t in moves(s, sides[k][1], limit):
            nd = d + c
            if nd < dist[k].get(t, float("inf")) - 1e-12 and nd <= cap + 1e-9:
                dist[k][t] = nd
                heapq.heappush(heaps[k], (nd, next(tie), t))
                other = dist[1 - k].get(t)
                if other is not None:
                    best = min(best, nd + other)
    return best if best <= cap + 1e-9 else float("inf")


def robot_mapping(root: Node, name: str) -> dict[str, object]:
    """A robot file mapping of the tree ``root`` (instances numbered depth first)."""
    modules: dict[str, dict[str, str]] = {}
    attach: dict[str, int] = {}
    counter = itertools.count(1)

    def write(n: Node) -> str:
        me = f"{KIND[n[0]]}{next(counter)}"
        modules[me] = {"type": n[0]}
        kids = n[2]
        if not kids:
            return me
        y = kids[0][1]
        parts = [write(k) for k in kids]
        for k, text in zip(kids, parts, strict=True):
            if len(kids) > 1 and k[1] != y:
                attach[re.match(r"[A-Z]\d+", text).group(0)] = k[1]  # type: ignore[union-attr]
        if len(kids) == 1:
            return f"{me}_{y} * {parts[0]}"
        return f"{me}_{y} * (" + " + ".join(parts) + ")"

    expression = write(root)
    data: dict[str, object] = {"name": name, "expression": expression, "modules": modules}
    if attach:
        data["attach"] = attach
    return data
