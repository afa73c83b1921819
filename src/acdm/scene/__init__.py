"""The scene of a robot: its shapes, joint axes, frames, labels and tools posed at ``q``,
built once for every renderer (the matplotlib pictures of :mod:`acdm.viz`, the web
page of :mod:`acdm.web`) from the compiled chains (:mod:`acdm.scene.frames`)."""

from typing import TYPE_CHECKING

from acdm.lazy import lazy_exports

if TYPE_CHECKING:
    from acdm.scene.closed import closed_scene
    from acdm.scene.model import RobotScene, SceneShape
    from acdm.scene.robot import robot_scene
else:  # the names load their module on first use (acdm.lazy)
    __getattr__, __dir__ = lazy_exports(__name__, {
        "acdm.scene.closed": ["closed_scene"],
        "acdm.scene.model": ["RobotScene", "SceneShape"],
        "acdm.scene.robot": ["robot_scene"],
    })

__all__ = ["RobotScene", "SceneShape", "closed_scene", "robot_scene"]
