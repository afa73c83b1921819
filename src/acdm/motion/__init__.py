"""Motion: joint-space and Cartesian trajectories, their simulation and CSV output."""

from acdm.motion.cartesian import CartesianPath, ctraj, interpolate_poses, slerp
from acdm.motion.simulate import SimulationResult, simulate
from acdm.motion.trajectory import JointTrajectory, jtraj, quintic, trapezoid

__all__ = ["CartesianPath", "JointTrajectory", "SimulationResult", "ctraj",
           "interpolate_poses", "jtraj", "quintic", "simulate", "slerp", "trapezoid"]
