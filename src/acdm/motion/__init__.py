"""Motion: joint-space and Cartesian trajectories, their simulation and CSV output;
collision-free joint paths (OMPL), their time-optimal timing (toppra) and task costs."""

from typing import TYPE_CHECKING

from acdm.lazy import lazy_exports

if TYPE_CHECKING:
    from acdm.motion.cartesian import CartesianPath, ctraj, interpolate_poses, slerp
    from acdm.motion.costs import CostFunction, CostTerm, MotionSamples, parse_cost
    from acdm.motion.drives import Drives, drive_torques, drives_of
    from acdm.motion.limits import LimitCheck, MotionLimits, check_motion
    from acdm.motion.planning import (
        NoPathError,
        PlannedPath,
        collision_free,
        plan_path,
        plan_through,
    )
    from acdm.motion.simulate import SimulationResult, simulate
    from acdm.motion.timing import TimedTrajectory, TimingError, time_parameterise
    from acdm.motion.trajectory import JointTrajectory, jtraj, quintic, trapezoid
else:  # the names load their module on first use (acdm.lazy)
    __getattr__, __dir__ = lazy_exports(__name__, {
        "acdm.motion.cartesian": ["CartesianPath", "ctraj", "interpolate_poses", "slerp"],
        "acdm.motion.costs": ["CostFunction", "CostTerm", "MotionSamples", "parse_cost"],
        "acdm.motion.drives": ["Drives", "drive_torques", "drives_of"],
        "acdm.motion.limits": ["LimitCheck", "MotionLimits", "check_motion"],
        "acdm.motion.planning": ["NoPathError", "PlannedPath", "collision_free", "plan_path",
                                 "plan_through"],
        "acdm.motion.simulate": ["SimulationResult", "simulate"],
        "acdm.motion.timing": ["TimedTrajectory", "TimingError", "time_parameterise"],
        "acdm.motion.trajectory": ["JointTrajectory", "jtraj", "quintic", "trapezoid"],
    })

__all__ = ["CartesianPath", "CostFunction", "CostTerm", "Drives", "JointTrajectory", "LimitCheck",
           "MotionLimits", "MotionSamples", "NoPathError", "PlannedPath", "SimulationResult",
           "TimedTrajectory", "TimingError", "check_motion", "collision_free", "ctraj",
           "drive_torques", "drives_of", "interpolate_poses", "jtraj", "parse_cost", "plan_path",
           "plan_through", "quintic", "simulate", "slerp", "time_parameterise", "trapezoid"]
