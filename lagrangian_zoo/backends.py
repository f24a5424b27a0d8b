"""Loaders for the tools users already have, one signature each (no arguments: the mechanism as
loaded, its parameters and variant included):

    mech.robot_wrapper()  -> pinocchio.RobotWrapper (model, visual and collision geometry models,
                             the spec's root joint), ready for pinocchio.visualize.MeshcatVisualizer
    mech.yourdfpy()       -> yourdfpy.URDF with its scene graph (trimesh scene: robot.scene)
    mech.mujoco()         -> mujoco.MjModel of the exported MJCF (lagrangian_zoo.mjcf)

An optional backend that is not installed raises ``BackendError`` naming the install command.
"""
from __future__ import annotations

import importlib
import io

from .errors import BackendError

# module -> (what it is for, the install command)
BACKENDS = {
    "mujoco": ("the MuJoCo loader and MJCF checks", 'pip install "lagrangian-zoo[mujoco]"'),
    "yourdfpy": ("the yourdfpy loader", 'pip install yourdfpy (a dependency of lagrangian-zoo: reinstall it)'),
    "pinocchio": ("the RobotWrapper loader", 'pip install pin (a dependency of lagrangian-zoo: reinstall it)'),
}


def require(module: str):
    """Import an optional backend, or raise BackendError naming the command that installs it."""
    try:
        return importlib.import_module(module)
    except ImportError:
        what, command = BACKENDS.get(module, ("this feature", f"pip install {module}"))
        raise BackendError(f"{module} is not installed; {what} needs it: {command}") from None


def robot_wrapper(mech):
    """A pinocchio.RobotWrapper of ``mech``: a copy of its model (root joint, gravity included) and
    the visual and collision geometry models of its URDF (primitives). A URDF without <collision>
    elements (the zoo's declare none) gets the visual shapes as its collision model, so that
    collision queries (pin.computeCollisions, distances) have the bodies' shapes to work on."""
    pin = require("pinocchio")
    model = pin.Model(mech.model)
    visual = pin.buildGeomFromUrdfString(model, mech.urdf, pin.GeometryType.VISUAL)
    collision = pin.buildGeomFromUrdfString(model, mech.urdf, pin.GeometryType.COLLISION)
    if collision.ngeoms == 0:
        collision = visual.copy()
    return pin.RobotWrapper(model, collision, visual)


def yourdfpy_urdf(mech):
    """A yourdfpy.URDF of ``mech``'s URDF, scene graph built (no meshes to load: primitives only)."""
    yourdfpy = require("yourdfpy")
    return yourdfpy.URDF.load(io.StringIO(mech.urdf), build_scene_graph=True, load_meshes=True)
