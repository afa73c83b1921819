"""Joint-level calculations: module bodies, gravity torques, inverse dynamics (RNEA),
ratings, payload capacity and speed limits. SI units inside (m, kg, N, N·m)."""

from acdm.dynamics.bodies import GRAVITY, Body, BodyModel, Payload, body_model
from acdm.dynamics.gravity import gravload
from acdm.dynamics.payload import MaxPayload, max_payload, parse_mass
from acdm.dynamics.ratings import JointRating, RatingReport, check_ratings
from acdm.dynamics.rnea import rne
from acdm.dynamics.speed import ToolSpeedBound, fastest_time, tool_speed_bound

__all__ = ["GRAVITY", "Body", "BodyModel", "JointRating", "MaxPayload", "Payload",
           "RatingReport", "ToolSpeedBound", "body_model", "check_ratings", "fastest_time",
           "gravload", "max_payload", "parse_mass", "rne", "tool_speed_bound"]
