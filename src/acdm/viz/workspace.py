"""The reachable workspace: sampled tool positions, a volume estimate and a picture.

Sampling. Joint vectors are drawn uniformly inside the joint ranges (seeded, so the same
call gives the same numbers) and mapped with the batched :meth:`Robot.fkine`, in batches
with a progress bar; positions are in the robot's length unit.

Volume (voxel occupancy with a boundary correction). Space is cut into cubes of side
``h``; a cube holding at least one sample is *occupied*; an occupied cube with an empty
face neighbour is a *boundary* cube. The interior cubes lie inside the workspace and the
boundary cubes straddle its surface, so the volume is bracketed by ``N_interior·h³`` and
``N_occupied·h³``; the estimate is the midpoint and its uncertainty half the bracket
(``N_boundary·h³/2``). ``h`` is chosen so that an occupied cube holds about
:data:`SAMPLES_PER_VOXEL` samples on average (so few interior cubes are missed). The
report also gives the estimate from half of the samples: a large change says the
sampling has not converged (thin or rarely reached regions).

Manipulability (Yoshikawa, :meth:`Robot.manipulability`) colours a subset of the points.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray
from tqdm import tqdm

from acdm.errors import ModelError

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from acdm.robot import Robot

__all__ = ["SAMPLES_PER_VOXEL", "SECTIONS", "VolumeEstimate", "Workspace", "plot_workspace",
           "sample_workspace", "save_workspace_plot", "snap", "summary_text", "voxel_volume"]

#: Average samples per occupied voxel aimed at when the voxel size is chosen.
SAMPLES_PER_VOXEL = 8.0

#: Each section (the view it is drawn in) and the axis across its plane.
SECTIONS = {"xy": 2, "xz": 1, "yz": 0}


def snap(value: float, scale: float) -> float:
    """``value`` rounded to a round number at the precision of ``scale`` (> 0): the
    nearest multiple of the power of ten at or below ``scale / 2``, so a centre a
    few µm off zero is 0 and the plane moves by at most a quarter of ``scale``.

    >>> snap(5.405e-06, 24.0), snap(-119.7, 24.0), snap(0.3377, 0.05)
    (0.0, -120.0, 0.34)
    """
    if not (math.isfinite(scale) and scale > 0):
        return value
    step = 10.0 ** math.floor(math.log10(scale / 2))
    return round(round(value / step) * step, 12) + 0.0


@dataclass(frozen=True)
class VolumeEstimate:
    """A voxel-occupancy volume estimate (length unit cubed).

    Attributes:
        volume: Midpoint estimate.
        uncertainty: Half the bracket ``[interior, occupied]``.
        voxel: Voxel side (length unit).
        occupied: Occupied voxels.
        boundary: Occupied voxels with an empty face neighbour.
    """

    volume: float
    uncertainty: float
    voxel: float
    occupied: int
    boundary: int


def voxel_volume(points: NDArray[np.float64], voxel: float) -> VolumeEstimate:
    """Volume of the region sampled by ``points`` ``(N, 3)`` with voxels of side ``voxel``.

    >>> rng = np.random.default_rng(0)
    >>> est = voxel_volume(rng.uniform(0, 1, (200_000, 3)), 0.05)   # the unit cube
    >>> abs(est.volume - 1.0) < est.uncertainty
    True
    """
    if voxel <= 0 or not math.isfinite(voxel):
        raise ModelError(f"voxel size must be a positive number, got {voxel!r}")
    idx = np.floor((points - points.min(axis=0)) / voxel).astype(np.int64) + 1
    dims = idx.max(axis=0) + 2
    grid = np.zeros(tuple(int(d) for d in dims), dtype=bool)
    grid[idx[:, 0], idx[:, 1], idx[:, 2]] = True
    interior = grid.copy()
    for axis in range(3):
        for shift in (1, -1):
            interior &= np.roll(grid, shift, axis=axis)
    occupied = int(grid.sum())
    inner = int(interior.sum())
    cube = voxel**3
    return VolumeEstimate((occupied + inner) / 2 * cube, (occupied - inner) / 2 * cube, voxel,
                          occupied, occupied - inner)


def _choose_voxel(points: NDArray[np.float64]) -> float:
    span = float(np.ptp(points, axis=0).max()) or 1.0
    voxel = span / 20
    for _ in range(3):
        occupied = voxel_volume(points, voxel).occupied
        voxel *= (len(points) / SAMPLES_PER_VOXEL / max(occupied, 1)) ** (-1 / 3)
    return voxel


@dataclass(frozen=True)
class Workspace:
    """Sampled workspace of one end effector.

    Attributes:
        positions: Tool positions ``(N, 3)`` (length unit).
        colour_index: Indices of the samples coloured by manipulability: ``"cloud"``
            (a subset of all) and the three sections ``"xy"``, ``"xz"``, ``"yz"``.
        manipulability: Manipulability of those samples.
        estimate: Volume estimate with all samples.
        half_estimate: The same with the first half of the samples.
        samples: N.
        end_effector: Its name.
        unit: Length unit.
        sections: The position (length unit) of each section's plane: ``"xy"`` at this
            z, ``"xz"`` at this y, ``"yz"`` at this x; near the workspace's centre,
            rounded to a round number (:func:`snap`).
        slab: Half the thickness of every section's slab (length unit).
    """

    positions: NDArray[np.float64]
    colour_index: dict[str, NDArray[np.int64]]
    manipulability: dict[str, NDArray[np.float64]]
    estimate: VolumeEstimate
    half_estimate: VolumeEstimate
    samples: int
    end_effector: str
    unit: str
    sections: dict[str, float]
    slab: float

    def summary(self) -> dict[str, Any]:
        """The numbers, for JSON (and the text panel): volumes in m³ (``value_m3``), lengths
        (``voxel_edge``, ``bounding_box``, ``reach``) in ``length_unit``."""
        p = self.positions
        reach = float(np.linalg.norm(p, axis=1).max())
        m = self.manipulability["cloud"]
        e, h = self.estimate, self.half_estimate
        u = self.unit
        m3 = _CUBIC_METRES[u]  # one unit for the volume, in text and JSON alike: m³
        return {
            "end_effector": self.end_effector, "samples": self.samples, "length_unit": u,
            "volume": {"value_m3": e.volume * m3, "uncertainty_m3": e.uncertainty * m3,
                       "method": "voxel occupancy, midpoint of [interior, occupied] voxels",
                       "voxel_edge": e.voxel, "occupied_voxels": e.occupied,
                       "boundary_voxels": e.boundary, "half_samples_m3": h.volume * m3},
            "bounding_box": {"min": p.min(axis=0).tolist(), "max": p.max(axis=0).tolist()},
            "reach": reach,
            "manipulability": {"samples": int(m.size), "min": float(m.min()),
                               "median": float(np.median(m)), "max": float(m.max())},
        }


#: Cubic metres per cubic length unit.
_CUBIC_METRES = {"mm": 1e-9, "cm": 1e-6, "m": 1.0}


def _joint_values(lo: NDArray[np.float64], hi: NDArray[np.float64], seed: int, batch: int,
                  start: int, n: int) -> NDArray[np.float64]:
    """The joint values of samples ``start … start + n - 1`` of batch ``start // batch``:
    each batch has its own seeded generator, so samples can be drawn again later."""
    rng = np.random.default_rng([seed, start // batch])
    return rng.uniform(lo, hi, (n, lo.shape[0]))


def sample_workspace(robot: Robot, samples: int = 1_000_000, *,
                     end_effector: str | int | None = None, seed: int = 0,
                     batch: int = 100_000, colour_samples: int = 20_000,
                     progress: bool | None = False) -> Workspace:
    """Sample the reachable positions of an end effector (see the module docstring)."""
    if samples < 100:
        raise ModelError(f"a workspace needs at least 100 samples, got {samples}")
    ee = None if robot.model.is_serial and end_effector is None else (
        end_effector if end_effector is not None else 0)
    name = robot.model.branch(ee).name
    lo, hi = robot.qlim
    out = np.empty((samples, 3))
    quiet = None if progress is None else not progress
    bar = tqdm(total=samples, desc="workspace", unit="sample", disable=quiet,
               leave=False, unit_scale=True)
    for start in range(0, samples, batch):
        n = min(batch, samples - start)
        out[start:start + n] = robot.fkine(_joint_values(lo, hi, seed, batch, start, n),
                                           ee)[:, :3, 3]
        bar.update(n)
    bar.close()
    voxel = _choose_voxel(out)
    slab = 0.05 * float(np.ptp(out, axis=0).max())
    centre = [snap(float(c), slab) for c in (out.max(axis=0) + out.min(axis=0)) / 2]
    picks = {"cloud": np.arange(min(colour_samples, samples))}
    for key, axis in SECTIONS.items():
        inside = np.flatnonzero(np.abs(out[:, axis] - centre[axis]) < slab)
        picks[key] = inside[: 3 * colour_samples]
    manip = {}
    for key, index in picks.items():
        manip[key] = _manipulability(robot, ee, lo, hi, seed, batch, index)
    return Workspace(out, picks, manip, voxel_volume(out, voxel),
                     voxel_volume(out[: samples // 2], voxel * 2 ** (1 / 3)), samples, name,
                     robot.units.length, {k: centre[a] for k, a in SECTIONS.items()}, slab)


def _manipulability(robot: Robot, ee: str | int | None, lo: NDArray[np.float64],
                    hi: NDArray[np.float64], seed: int, batch: int,
                    index: NDArray[np.int64]) -> NDArray[np.float64]:
    if index.size == 0:
        return np.zeros(0)
    Q = np.empty((index.size, robot.dof))
    for b in np.unique(index // batch):
        mine = (index // batch) == b
        Qb = _joint_values(lo, hi, seed, batch, int(b) * batch, batch)
        Q[mine] = Qb[index[mine] - int(b) * batch]
    return np.asarray(robot.manipulability(Q, ee), dtype=np.float64).reshape(-1)


def summary_text(ws: Workspace) -> str:
    """The numbers of :meth:`Workspace.summary` as lines of text."""
    s = ws.summary()
    v = s["volume"]
    u = ws.unit
    scale, cu = 1.0, "m³"  # the summary's volumes are in m³ already
    lo, hi = s["bounding_box"]["min"], s["bounding_box"]["max"]
    m = s["manipulability"]
    return "\n".join([
        f"end effector: {ws.end_effector}",
        f"samples: {ws.samples:,}",
        f"volume: {v['value_m3'] * scale:.4g} ± {v['uncertainty_m3'] * scale:.2g} {cu}",
        f"  (half the samples: {v['half_samples_m3'] * scale:.4g} {cu})",
        f"voxel: {v['voxel_edge']:.4g} {u}, {v['occupied_voxels']:,} occupied,",
        f"  {v['boundary_voxels']:,} on the boundary",
        f"reach: {s['reach']:.4g} {u}",
        f"x: {lo[0]:.4g} … {hi[0]:.4g} {u}",
        f"y: {lo[1]:.4g} … {hi[1]:.4g} {u}",
        f"z: {lo[2]:.4g} … {hi[2]:.4g} {u}",
        f"manipulability ({m['samples']:,} samples):",
        f"  min {m['min']:.3g}, median {m['median']:.3g}, max {m['max']:.3g}",
    ])


def plot_workspace(robot: Robot, ws: Workspace, *, title: str | None = None,
                   dpi: int = 100) -> Figure:
    """A figure for a report: three orthogonal views as in a technical drawing — the top
    view (x–y) above the front view (x–z), the side view (y–z) beside it, each axis
    over the same range in every view — each with every sampled position projected in
    grey and a section through the centre (a slab of ±5 % of the extent, its plane at
    a round position) coloured by manipulability; axes in the robot's length unit at
    equal scale; the numbers and the colour scale beside them."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(11, 9), dpi=dpi)
    FigureCanvasAgg(fig)
    u, names = ws.unit, "xyz"
    vmax = float(np.quantile(ws.manipulability["cloud"], 0.97)) or 1.0
    grey = ws.positions[ws.colour_index["cloud"]]
    grid = fig.add_gridspec(2, 2, width_ratios=_spans(ws, (0, 1)),
                            height_ratios=_spans(ws, (1, 2)))
    top, front, side = (fig.add_subplot(grid[r, c]) for r, c in ((0, 0), (1, 0), (1, 1)))
    lo, hi = ws.positions.min(axis=0), ws.positions.max(axis=0)
    pad = 0.04 * float(np.max(hi - lo) or 1.0)
    limits = [(float(a) - pad, float(b) + pad) for a, b in zip(lo, hi, strict=True)]
    sc = None
    for ax, key, (i, j), view in ((top, "xy", (0, 1), "top view"),
                                  (front, "xz", (0, 2), "front view"),
                                  (side, "yz", (1, 2), "side view")):
        ax.scatter(grey[:, i], grey[:, j], s=0.5, c="0.82", linewidths=0, rasterized=True)
        cut = ws.positions[ws.colour_index[key]]
        sc = ax.scatter(cut[:, i], cut[:, j], c=ws.manipulability[key], s=0.8,
                        cmap="viridis", vmin=0, vmax=vmax, linewidths=0, rasterized=True)
        ax.set_xlim(*limits[i])  # the same x (y, z) range in every view that shows it
        ax.set_ylim(*limits[j])
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel(f"{names[i]} [{u}]", fontsize=9)
        ax.set_ylabel(f"{names[j]} [{u}]", fontsize=9)
        ax.tick_params(labelsize=8)
        ax.grid(True, linewidth=0.3, alpha=0.5)
        across = names[SECTIONS[key]]
        ax.set_title(f"{view} ({names[i]}–{names[j]}): section {across} = "
                     f"{ws.sections[key]:g} ± {ws.slab:.3g} {u}", fontsize=9)
    panel = fig.add_subplot(grid[0, 1])
    panel.axis("off")
    panel.text(0.04, 0.98, summary_text(ws) + "\n\ngrey: every position projected;\n"
               "colour: the section's samples", va="top", ha="left", family="monospace",
               fontsize=8.5, transform=panel.transAxes)
    assert sc is not None
    cbar = fig.colorbar(sc, ax=panel, location="bottom", fraction=0.07, pad=0.02, shrink=0.9)
    cbar.set_label("manipulability (Yoshikawa)", fontsize=8)
    cbar.ax.tick_params(labelsize=7)
    fig.suptitle(title if title is not None else f"workspace of {robot.name}:  "
                 f"{robot.expression}  ({ws.samples:,} samples)", fontsize=11)
    fig.subplots_adjust(left=0.08, right=0.97, bottom=0.06, top=0.93, wspace=0.25, hspace=0.25)
    return fig


def _spans(ws: Workspace, axes: tuple[int, int]) -> list[float]:
    """Relative sizes of two panels along a figure direction, from the workspace's
    extents on ``axes`` (each at least a third of the other, so no panel vanishes)."""
    span = np.ptp(ws.positions, axis=0)
    a, b = (float(span[k]) or 1.0 for k in axes)
    return [max(a, b / 3), max(b, a / 3)]


def save_workspace_plot(robot: Robot, ws: Workspace, path: str | Path, *, dpi: int = 100
                        ) -> Path:
    """Write :func:`plot_workspace` to ``path`` (``.png``, ``.svg`` or ``.pdf``)."""
    target = Path(path)
    if target.suffix.lower() not in (".png", ".svg", ".pdf"):
        raise ModelError(f"picture file {str(target)!r} must end in .png, .svg or .pdf")
    target.parent.mkdir(parents=True, exist_ok=True)
    fig = plot_workspace(robot, ws, dpi=dpi)
    meta = {"Software": None} if target.suffix.lower() == ".png" else {}
    fig.savefig(target, dpi=dpi, metadata=meta)
    return target
