"""Assembly modes as products of independent legs (the joint-space search's last step).

With the main platform's pose fixed, the loop equations of a single closed sum split
into one block per *component*: the arcs joined through the platforms inside a leg
(a nested sum, e.g. the parallelogram of a Delta leg) or through a shared passive
joint. Each component then has its own configurations, and every combination of them
is an assembly mode. The random search meets the combinations by chance (the Delta with
parallelograms: 2 platform positions × 2³ wrist-bar flips = 16), so a rare one can be
missed although each of its legs' configurations was seen in another mode; this step
builds every missing combination from the configurations seen (for each main-platform
pose found) and polishes it with the loop-closure Newton, which only confirms it.
Components without a platform of their own change no platform pose, so they add no
mode and are left out.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from acdm.parallel.batch import BatchOutcome, close_all
from acdm.parallel.fk import Assembly, same_pose
from acdm.parallel.model import BASE, ClosedChainModel

__all__ = ["Factors", "components", "missing_combinations"]

Array = NDArray[np.float64]


def components(model: ClosedChainModel) -> list[tuple[tuple[int, ...], tuple[int, ...]]] | None:
    """The components with platforms of their own (module docstring): each one's joints
    (indices into ``q``) and platforms; ``None`` when the mechanism does not split so
    (no such component, or an arc starting on the main platform)."""
    main = model.main
    if any(arc.root == main for arc in model.arcs):
        return None
    parent = list(range(len(model.arcs)))

    def find(a: int) -> int:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    def join(group: list[int]) -> None:
        for a in group[1:]:
            parent[find(a)] = find(group[0])

    for p in range(model.n_platforms):
        if p != main:
            join([a for a, arc in enumerate(model.arcs) if p in (arc.root, arc.target)])
    for j in model.passive_joints:
        join([a for a, arc in enumerate(model.arcs) if j in arc.joints])
    groups: dict[int, list[int]] = {}
    for a in range(len(model.arcs)):
        groups.setdefault(find(a), []).append(a)
    out = []
    for arcs in groups.values():
        platforms = sorted({p for a in arcs for p in (model.arcs[a].root, model.arcs[a].target)
                            if p not in (BASE, main)})
        if platforms:
            joints = sorted({j for a in arcs for j in model.arcs[a].joints
                             if not model.actuated_flags[j]})
            out.append((tuple(joints), tuple(platforms)))
    return out or None


@dataclass(eq=False)
class Factors:
    """The factors of the leg product met so far: the main-platform poses and, for each,
    every component's configurations (its platforms' poses). The joint-space search
    stops when no new factor appears for a while: the combinations follow from them
    (:func:`missing_combinations`).

    Attributes:
        model: The closed-chain model.
        parts: Its components (:func:`components`).
        seen: Per main-platform pose: the pose ``(1, 4, 4)`` and per component the
            configurations met.
    """

    model: ClosedChainModel
    parts: list[tuple[tuple[int, ...], tuple[int, ...]]]
    seen: list[tuple[Array, list[list[Array]]]] = field(default_factory=list)

    @classmethod
    def of(cls, model: ClosedChainModel) -> Factors | None:
        """The factors of a mechanism that splits into components, else ``None``."""
        parts = components(model)
        return None if parts is None else cls(model, parts)

    def add(self, X: Array) -> bool:
        """Record the platform poses ``X`` ``(P, 4, 4)`` of a mode; whether it brought
        a new factor (a new main-platform pose, or a component's new configuration)."""
        m = self.model
        main = X[[m.main]]
        configs = [X[list(platforms)] for _, platforms in self.parts]
        for pose, known in self.seen:
            if same_pose(main, pose, m.scale):
                new = False
                for c, mine in zip(configs, known, strict=True):
                    if not any(same_pose(c, k, m.scale) for k in mine):
                        mine.append(c)
                        new = True
                return new
        self.seen.append((main, [[c] for c in configs]))
        return True


def _configs(model: ClosedChainModel, modes: list[Assembly], platforms: tuple[int, ...]
             ) -> list[int]:
    """Indices of the modes with distinct poses of ``platforms``, first of each."""
    out: list[int] = []
    for i, a in enumerate(modes):
        if not any(same_pose(a.X[list(platforms)], modes[k].X[list(platforms)], model.scale)
                   for k in out):
            out.append(i)
    return out


def missing_combinations(model: ClosedChainModel, found: list[Assembly], *, tol: float
                         ) -> BatchOutcome | None:
    """Every combination of the components' configurations seen with one main-platform
    pose that no mode of ``found`` has, polished (``None``: none missing)."""
    parts = components(model)
    if parts is None or not found:
        return None
    main = model.main
    q_rows, X_rows = [], []
    groups: list[list[Assembly]] = []
    for a in found:  # the modes by main-platform pose
        g = next((g for g in groups if same_pose(a.X[[main]], g[0].X[[main]], model.scale)),
                 None)
        if g is None:
            groups.append([a])
        else:
            g.append(a)
    for modes in groups:
        options = [_configs(model, modes, platforms) for _, platforms in parts]
        for combo in itertools.product(*options):
            q = modes[0].q.copy()
            X = modes[0].X.copy()
            for (joints, platforms), k in zip(parts, combo, strict=True):
                q[list(joints)] = modes[k].q[list(joints)]
                X[list(platforms)] = modes[k].X[list(platforms)]
            if not any(same_pose(X, a.X, model.scale) for a in modes):
                q_rows.append(q)
                X_rows.append(X)
    if not q_rows:
        return None
    return close_all(model, np.array(q_rows), np.array(X_rows), tol=tol)
