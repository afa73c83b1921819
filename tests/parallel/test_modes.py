"""Every real assembly mode (``fkine(..., modes="all")``) against independent counts.

The 3-RPR's modes are counted by scanning the rotation angle: for each angle the two
differences of the leg equations give the platform position (a 2×2 linear system), and
the first leg's equation is then a function of the angle alone whose sign changes are
the modes. The Stewart platform's modes are counted by scipy's least squares on the six
leg lengths ``|p + R b_i − a_i|`` from many random poses. Neither uses acdm's model.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from acdm.parallel.constraints import loop_equations
from acdm.parallel.modes import sextic
from tests.parallel.helpers import leg_lengths, make, pose, robot, rpy_matrix

# A 3-RPR with six real assembly modes (found by a random search over geometries, then
# rounded; mm): base joints a_i, platform joints b_i (platform frame), leg lengths.
A = np.array([[0.0, 0.0], [186.1, 0.0], [62.9, 124.3]])
B = np.array([[0.0, 0.0], [176.6, 0.0], [-49.4, 149.9]])
RHO = np.array([203.5, 115.3, 221.3])


def _rpr() -> dict[str, object]:
    names = [("R1", "D2", "R3"), ("R4", "D5", "R6"), ("R7", "D8", "R9")]
    modules: dict[str, object] = {"L10": {"dh": {}}}
    branches = {}
    for (r1, d, r2), a, b in zip(names, A, B, strict=True):
        modules.update({r1: {"dh": {}}, d: {"dh": {"alpha": "-pi/2"}},
                        r2: {"dh": {"alpha": "pi/2"}}})
        branches[r1] = {"base": {"xyz": [*a.tolist(), 0]}, "platform": {"xyz": [*b.tolist(), 0]}}
    return {"name": "rpr6", "expression": "(R1 · D2 · R3 + R4 · D5 · R6 + R7 · D8 · R9) · L10",
            "actuated": ["D2", "D5", "D8"], "branches": branches,
            "platform_home": {"xyz": [60, 100, 0]}, "modules": modules}


def _scan_modes(a: np.ndarray, b: np.ndarray, rho: np.ndarray, n: int = 200_000
                ) -> list[tuple[float, np.ndarray]]:
    """Poses ``(φ, p)`` with ``|p + R(φ) b_i − a_i| = ρ_i``, by sign changes over φ."""
    phi = np.linspace(-math.pi, math.pi, n, endpoint=False)

    def residual(f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        c, s = np.cos(f), np.sin(f)
        Rb = np.stack([c[:, None] * b[:, 0] - s[:, None] * b[:, 1],
                       s[:, None] * b[:, 0] + c[:, None] * b[:, 1]], axis=-1)  # (n, 3, 2)
        u = Rb - a                                                            # p + u_i
        M = 2 * (u[:, 1:] - u[:, :1])                                         # (n, 2, 2)
        r = rho[1:] ** 2 - rho[0] ** 2 - (u[:, 1:] ** 2).sum(-1) + (u[:, 0] ** 2).sum(-1)[:, None]
        p = np.linalg.solve(M, r[..., None])[..., 0]
        return (((p + u[:, 0]) ** 2).sum(-1) - rho[0] ** 2), p

    g, _ = residual(phi)
    roots = []
    for k in np.nonzero(np.sign(g) != np.sign(np.roll(g, -1)))[0]:
        lo, hi = phi[k], phi[k] + 2 * math.pi / n
        for _ in range(60):  # bisection
            mid = 0.5 * (lo + hi)
            if np.sign(residual(np.array([mid]))[0][0]) == np.sign(residual(np.array([lo]))[0][0]):
                lo = mid
            else:
                hi = mid
        f = 0.5 * (lo + hi)
        roots.append((f, residual(np.array([f]))[1][0]))
    return roots


def _loop_residual(r, mode) -> float:  # type: ignore[no-untyped-def]
    m = r.model
    X = np.array([mode.platforms[n] for n in m.platforms])
    eq = loop_equations(m, mode.q, X)
    return max(eq.err_pos, eq.err_rot)


def test_planar_3rpr_has_its_six_modes_from_the_sextic() -> None:
    r = make(_rpr())
    res = r.fkine(RHO, modes="all")
    independent = _scan_modes(A, B, RHO)
    assert len(independent) == 6
    assert res.search == "sextic" and res.success
    assert len(res.modes) == len(independent) == 6 and not res.rejected
    for mode in res.modes:
        assert _loop_residual(r, mode) <= 1e-9
        T = mode.platform
        lengths = np.linalg.norm(T[:2, 3] + B @ T[:2, :2].T - A, axis=1)
        assert np.abs(lengths - RHO).max() <= 1e-9
    phis = sorted(math.atan2(m.platform[1, 0], m.platform[0, 0]) for m in res.modes)
    assert np.allclose(phis, sorted(f for f, _ in independent), atol=1e-8)
    # the polynomial is the sextic: degree 8 in tan(φ/2) with the factor 1 + τ² out
    six, *_ = sextic(A, B, RHO**2)
    assert len(six) == 7 and abs(six[-1]) > 0
    # the default keeps answering with the mode nearest the reference, and fewer modes
    near = r.fkine(RHO)
    assert near.success and len(near.modes) <= 6
    assert np.abs(near.platform - res.platform).max() <= 1e-9


def _stewart_count(lengths: np.ndarray, n_starts: int) -> list[np.ndarray]:
    from scipy.optimize import least_squares

    from tests.parallel.helpers import anchors

    a, b = anchors("stewart-6ups")
    rng = np.random.default_rng(11)

    def f(x: np.ndarray) -> np.ndarray:
        R = rpy_matrix(*x[3:])
        return np.linalg.norm(x[:3] + b @ R.T - a, axis=1) - lengths

    found: list[np.ndarray] = []
    for _ in range(n_starts):
        x0 = np.concatenate([rng.uniform(-700, 700, 3), rng.uniform(-math.pi, math.pi, 3)])
        sol = least_squares(f, x0, method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15)
        if np.abs(f(sol.x)).max() > 1e-8:
            continue
        T = pose(rpy_matrix(*sol.x[3:]), sol.x[:3])
        if not any(np.abs(T - S).max() < 1e-5 for S in found):
            found.append(T)
    return found


def test_stewart_platform_modes_match_an_independent_multi_start_count() -> None:
    r = robot("stewart-6ups")
    lengths = leg_lengths("stewart-6ups", pose(rpy_matrix(0.1, -0.05, 0.2), [30, -20, 650]))
    res = r.fkine(lengths, modes="all")
    independent = _stewart_count(lengths, 200)  # the 8th mode appears by the 35th start
    assert res.search == "multi-start" and res.success
    assert len(res.modes) >= 8 and len(res.modes) == len(independent)
    for mode in res.modes:
        assert _loop_residual(r, mode) <= 1e-9
        assert np.abs(leg_lengths("stewart-6ups", mode.platform) - lengths).max() <= 1e-9
        assert min(np.abs(mode.platform - T).max() for T in independent) <= 1e-6


def test_the_five_bar_modes_are_its_circle_circle_points() -> None:
    from tests.parallel.helpers import five_bar_points

    r = robot("five-bar")
    res = r.fkine([1.2, 1.9], modes="all")
    points = five_bar_points(1.2, 1.9)
    assert res.search == "circle-circle" and len(res.modes) == len(points) == 2
    for mode in res.modes:
        assert _loop_residual(r, mode) <= 1e-9
        assert min(np.abs(mode.platform[:2, 3] - p).max() for p in points) <= 1e-9


def test_unknown_modes_value_is_refused() -> None:
    from acdm.errors import ModelError

    with pytest.raises(ModelError, match="'nearest' or 'all'"):
        robot("five-bar").fkine([1.2, 1.9], modes="every")
