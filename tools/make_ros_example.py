"""Writes the STL meshes of the example ROS package examples/ros/tiny_arm_description
(run once; the files are committed): boxes and a cylinder of a few centimetres, in
metres, as a ROS package's meshes are."""

from pathlib import Path

import trimesh

HERE = (Path(__file__).resolve().parents[1] / "examples" / "ros" / "tiny_arm_description"
        / "meshes")

if __name__ == "__main__":
    HERE.mkdir(parents=True, exist_ok=True)
    shapes = {
        "base.stl": trimesh.creation.box((0.2, 0.2, 0.1)),
        "link_1.stl": trimesh.creation.cylinder(radius=0.06, height=0.3, sections=12),
        "link_2.stl": trimesh.creation.box((0.06, 0.06, 0.4)),
        "link_3.stl": trimesh.creation.box((0.05, 0.05, 0.3)),
    }
    for name, mesh in shapes.items():
        mesh.export(HERE / name, file_type="stl")
