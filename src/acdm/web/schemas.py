"""Request bodies of the web configurator's JSON endpoints (pydantic; they make the
OpenAPI schema). Every number must be finite: NaN and ±inf are refused with 422."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field

__all__ = ["DiffRequest", "IKRequest", "OpenRequest", "ParseRequest", "PoseRequest",
           "RobotRequest", "SceneRequest", "SymbolicRequest", "Target", "TorqueRequest"]

def _number(value: Any) -> Any:
    """A number typed into a field, as text too: ``"273,0"`` (a decimal comma),
    ``" 1.5e2 "``; a comma is read as the decimal point only when the text has no
    point (``"1,234.5"`` is refused rather than guessed)."""
    if isinstance(value, str):
        text = value.strip().replace("\u2212", "-")  # the minus sign of a typeset number
        if "," in text and "." not in text and text.count(",") == 1:
            text = text.replace(",", ".")
        return text
    return value


#: A finite float (NaN and ±inf are refused).
Finite = Annotated[float, Field(allow_inf_nan=False)]
#: A finite float that may arrive as text with a decimal comma (a typed field).
Typed = Annotated[float, BeforeValidator(_number), Field(allow_inf_nan=False)]
TypedVec3 = Annotated[list[Typed], Field(min_length=3, max_length=3)]
#: A joint vector (rad for R joints, the robot's length unit for D joints).
JointVector = Annotated[list[Finite], Field(max_length=64)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


class ParseRequest(_Strict):
    """An expression to parse (up to 2000 characters)."""

    expression: Annotated[str, Field(max_length=2000)]


class RobotRequest(_Strict):
    """A robot as the content of a robot file (``name``, ``units``, ``expression``,
    ``modules``, optional ``base``/``tool``); the server chooses the catalogs."""

    robot: dict[str, Any]


class PoseRequest(RobotRequest):
    """A robot and joint values (``q``; zeros when omitted). For a closed chain ``q``
    holds the actuated joints and ``q_full`` (optional) every joint of the assembly
    shown, from which the new one is found (the same assembly mode)."""

    q: JointVector | None = None
    q_full: JointVector | None = None


class SceneRequest(PoseRequest):
    """A pose request; for a closed chain also ``search`` (seek every assembly mode
    with random starts) and ``mode`` (which of the modes found to draw, from 0).
    ``poses_only``: the shapes' world poses alone (their geometry comes once from
    ``/api/geometry``); ``floor``: check the shapes against the floor too."""

    search: bool = False
    mode: Annotated[int, Field(ge=0, le=1000)] | None = None
    poses_only: bool = False
    floor: bool = False


class OpenRequest(_Strict):
    """A robot file's text (YAML or JSON) and its file name (for messages)."""

    text: Annotated[str, Field(max_length=60_000)]
    name: Annotated[str, Field(max_length=200)] = ""


class SymbolicRequest(RobotRequest):
    """A robot and, for a tree, the end effector whose ``A_i`` and ``T`` to give;
    ``part`` ``"A"`` asks for the ``A_i`` alone (answered at once), ``"T"`` for ``T``
    alone, ``"all"`` (the default) for both."""

    end_effector: Annotated[str, Field(max_length=100)] | None = None
    part: Literal["all", "A", "T"] = "all"


class TorqueRequest(PoseRequest):
    """Joint-level check at ``q`` with a payload at the tool (``com`` in the tool frame,
    length unit); the payload's numbers may be text with a decimal comma."""

    payload_kg: Annotated[float, BeforeValidator(_number),
                          Field(ge=0, le=1e5, allow_inf_nan=False)] = 0.0
    com: TypedVec3 = Field(default_factory=lambda: [0.0, 0.0, 0.0])
    end_effector: Annotated[str, Field(max_length=100)] | None = None


class Target(_Strict):
    """A tool pose: position (length unit) and roll-pitch-yaw (rad, ``RotZ·RotY·RotX``);
    each number may be text as typed, with a decimal comma (``"273,0"``)."""

    xyz: TypedVec3
    rpy: TypedVec3 = Field(default_factory=lambda: [0.0, 0.0, 0.0])


class IKRequest(RobotRequest):
    """A robot, a target tool pose and the start ``q0`` (zeros when omitted); for a
    closed chain the assembly to start from, ``q_full``. ``orientation``: ``full`` (the
    whole pose), ``ignore`` (the position only) or ``free-yaw`` (the position and the
    tool's tilt; the turn about the world z is free)."""

    target: Target
    q0: JointVector | None = None
    q_full: JointVector | None = None
    end_effector: Annotated[str, Field(max_length=100)] | None = None
    orientation: Literal["full", "ignore", "free-yaw"] = "full"


class DiffRequest(RobotRequest):
    """Two robots: ``robot`` (assembled now) and ``target`` (wanted), both as robot-file
    content, and optional operation ``costs`` (``detach``, ``attach``, ``turn``,
    ``swap``; docs/reconfiguration.md)."""

    target: dict[str, Any]
    costs: dict[str, Annotated[float, Field(ge=0, le=1e6, allow_inf_nan=False)]] | None = None
