"""Random serial assemblies of CoBRA modules, and an independent pinocchio model of
each, built here from the database's JSON transforms (not from acdm's model).

CoBRA's rules, as Timor implements them: the base connector's frame is the world
frame turned half a turn about x (``RotX(π)``); two joined connectors face each other
(the child connector's frame is the parent connector's times ``RotX(π)``); a body's
frame is its connector's frame times the inverse of the connector's pose; a joint's
frame is its parent body's frame times ``poseParent``, the joint turns about (slides
along) that frame's z axis, and the child body's frame is the joint frame times
``poseChild``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tests.sets import IMPROV

ROOT = Path(__file__).resolve().parents[2]
ROT_X_PI = np.diag([1.0, -1.0, -1.0, 1.0])


def _inv(T: np.ndarray) -> np.ndarray:
    out = np.eye(4)
    out[:3, :3] = T[:3, :3].T
    out[:3, 3] = -T[:3, :3].T @ T[:3, 3]
    return out


@dataclass(frozen=True)
class Module:
    """A module of the database as this test reads it."""

    name: str
    data: dict[str, Any]

    def connectors(self) -> list[tuple[str, dict[str, Any]]]:
        return [(b["ID"], c) for b in self.data["bodies"] for c in b["connectors"]]

    def mount(self) -> dict[str, Any]:
        """The connector the previous module joins: a base connector, else the first
        female one (acdm's documented rule)."""
        cons = [c for _, c in self.connectors()]
        for c in cons:
            if c["type"] == "base":
                return c
        return next((c for c in cons if c["gender"] == "f"), cons[0])

    def outputs(self) -> list[dict[str, Any]]:
        mount = self.mount()
        return [c for _, c in self.connectors() if c is not mount]


def read(path: Path) -> list[Module]:
    data = json.loads(path.read_text())
    return [Module(m["header"]["name"], m) for m in data["modules"]]


def fits(out: dict[str, Any], mount: dict[str, Any]) -> bool:
    genders = {out["gender"][0], mount["gender"][0]}
    return (out["type"] == mount["type"] and list(np.atleast_1d(out["size"]))
            == list(np.atleast_1d(mount["size"])) and (genders == {"f", "m"}
                                                       or genders == {"h"}))


@dataclass(frozen=True)
class Assembly:
    """A serial assembly: modules in order and the output connector code of each."""

    modules: tuple[Module, ...]
    codes: tuple[int, ...]

    def robot_mapping(self, path: Path, unit: str = "m") -> dict[str, Any]:
        """An acdm robot file (as a mapping) of the assembly."""
        terms, bindings = [], {}
        for k, (m, code) in enumerate(zip(self.modules, self.codes, strict=True), start=1):
            n = sum(1 for j in m.data["joints"] if j["type"] != "fixed")
            letter = "L" if n == 0 else "N" if n > 1 else (
                "D" if m.data["joints"][0]["type"] == "prismatic" else "R")
            terms.append(f"{letter}{k}_{code}")
            bindings[f"{letter}{k}"] = {"type": m.name}
        return {"name": "assembly", "units": {"length": unit}, "catalogs": [str(path)],
                "expression": " · ".join(terms), "modules": bindings}


def random_assembly(modules: list[Module], rng: np.random.Generator,
                    length: int) -> Assembly:
    """A base module, then random modules whose mount fits, up to ``length`` modules
    (shorter when nothing fits the last output; joint modules weighted 3:1 over links).
    Random connector choice where a module has several outputs that fit something."""
    usable = modules  # IMPROV's L5 too: its non-physical inertia is used as given
    bases = [m for m in usable if m.mount()["type"] == "base"]
    chain = [bases[int(rng.integers(len(bases)))]]
    codes: list[int] = []

    def options(module: Module) -> list[tuple[int, Module]]:
        return [(code, m) for code, out in enumerate(module.outputs(), start=1)
                for m in usable if m.mount()["type"] != "base" and fits(out, m.mount())]

    while True:
        last = chain[-1]
        outs = list(enumerate(last.outputs(), start=1))
        found = options(last)
        if len(chain) < length - 1:  # keep going: prefer modules that can carry more
            found = [(c, m) for c, m in found if options(m)] or found
        if len(chain) == length or not found:
            codes.append(int(outs[int(rng.integers(len(outs)))][0]))
            return Assembly(tuple(chain), tuple(codes))
        # Joint modules three times as likely as links, for arms with many joints.
        weights = np.array([3.0 if m.data["joints"] else 1.0 for _, m in found])
        code, nxt = found[int(rng.choice(len(found), p=weights / weights.sum()))]
        codes.append(code)
        chain.append(nxt)


def l5_assembly() -> Assembly:
    """IMPROV's base · PB21 · L1 · PB22 · L5 · PB23: L5 (an inertia that breaks the
    triangle inequality) carries the wrist."""
    modules = {m.name: m for m in read(IMPROV)}
    names = ("base", "PB21", "L1", "PB22", "L5", "PB23")
    return Assembly(tuple(modules[n] for n in names), (1,) * len(names))


def pinocchio_model(assembly: Assembly) -> tuple[Any, list[int]]:
    """A pinocchio model of the assembly from the JSON transforms, and the frame ids of
    every module's output connector (the module frame of the next one)."""
    import pinocchio as pin

    model = pin.Model()
    frames: list[int] = []
    parent_joint = 0
    # World placement of the current module's mount connector, relative to parent_joint.
    mount_in_joint = ROT_X_PI.copy()
    for k, (m, code) in enumerate(zip(assembly.modules, assembly.codes, strict=True)):
        bodies = {b["ID"]: b for b in m.data["bodies"]}
        mount = m.mount()
        mount_body = next(bid for bid, c in m.connectors() if c is mount)
        body_in_joint = {mount_body: (parent_joint, mount_in_joint @ _inv(np.array(mount["pose"])))}
        pending = list(m.data["joints"])
        while pending:  # the module's joints from the mount body outwards
            j = next(j for j in pending if j["parent"] in body_in_joint)
            pending.remove(j)
            pj, T = body_in_joint[j["parent"]]
            placement = T @ np.array(j["poseParent"])
            if j["type"] == "fixed":
                body_in_joint[j["child"]] = (pj, placement @ np.array(j["poseChild"]))
                continue
            jm = pin.JointModelRZ() if j["type"] in ("revolute", "continuous") \
                else pin.JointModelPZ()
            jid = model.addJoint(pj, jm, pin.SE3(placement), f"m{k}_{j['ID']}")
            body_in_joint[j["child"]] = (jid, np.array(j["poseChild"]))
        out = m.outputs()[code - 1]
        out_body = next(bid for bid, c in m.connectors() if c is out)
        jid, T = body_in_joint[out_body]
        pose = T @ np.array(out["pose"])
        frames.append(model.addFrame(pin.Frame(f"m{k}_out", jid, 0, pin.SE3(pose),
                                               pin.FrameType.OP_FRAME)))
        parent_joint, mount_in_joint = jid, pose @ ROT_X_PI
        del bodies
    return model, frames
