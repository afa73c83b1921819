"""Joint-level calculations: module bodies, gravity torques, inverse dynamics (RNEA),
ratings, payload capacity and speed limits. SI units inside (m, kg, N, N·m)."""

from typing import TYPE_CHECKING

from acdm.lazy import lazy_exports

if TYPE_CHECKING:
    from acdm.dynamics.bodies import GRAVITY, Body, BodyModel, Payload, body_model
    from acdm.dynamics.gravity import gravload
    from acdm.dynamics.payload import MaxPayload, max_payload, parse_mass
    from acdm.dynamics.ratings import JointRating, RatingReport, check_ratings
    from acdm.dynamics.rnea import rne
    from acdm.dynamics.speed import ToolSpeedBound, fastest_time, tool_speed_bound
else:  # the names load their module on first use (acdm.lazy)
    __getattr__, __dir__ = lazy_exports(__name__, {
        "acdm.dynamics.bodies": ["Body", "BodyModel", "GRAVITY", "Payload", "body_model"],
        "acdm.dynamics.gravity": ["gravload"],
        "acdm.dynamics.payload": ["MaxPayload", "max_payload", "parse_mass"],
        "acdm.dynamics.ratings": ["JointRating", "RatingReport", "check_ratings"],
        "acdm.dynamics.rnea": ["rne"],
        "acdm.dynamics.speed": ["ToolSpeedBound", "fastest_time", "tool_speed_bound"],
    })

__all__ = ["GRAVITY", "Body", "BodyModel", "JointRating", "MaxPayload", "Payload",
           "RatingReport", "ToolSpeedBound", "body_model", "check_ratings", "fastest_time",
           "gravload", "max_payload", "parse_mass", "rne", "tool_speed_bound"]
