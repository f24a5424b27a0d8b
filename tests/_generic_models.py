"""Toy models (tests/models/*.urdf) and one example-robot-data model for the generic-core tests.

Each loader returns a fresh pin.Model so a test may change gravity, damping or friction freely.
"""
from __future__ import annotations

import importlib.metadata
import sysconfig
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

MODELS = Path(__file__).parent / "models"
ERD_ROBOTS = Path("cmeel.prefix") / "share" / "example-robot-data" / "robots"


def urdf_text(name: str) -> str:
    return (MODELS / f"{name}.urdf").read_text()


def free_flyer(gravity: bool = True) -> pin.Model:
    """Free-floating base + unaligned revolute arm + prismatic slider: nq = 9, nv = 8."""
    model = pin.buildModelFromXML(urdf_text("free_flyer_arm_slider"), pin.JointModelFreeFlyer())
    if not gravity:
        model.gravity.linear = np.zeros(3)
    return model


def rail_block() -> pin.Model:
    return pin.buildModelFromXML(urdf_text("rail_block"))


def skate() -> pin.Model:
    """Prismatic x, prismatic y, revolute yaw: q = v-coordinates = (x, y, th)."""
    return pin.buildModelFromXML(urdf_text("skate"))


def skate_planar() -> pin.Model:
    """The same sleigh body on a planar root joint: q = (x, y, cos th, sin th), v body-frame."""
    return pin.buildModelFromXML(urdf_text("skate_body"), pin.JointModelPlanar())


def erd_robot_file(relative: str) -> Path:
    """A file of example-robot-data, which ships data only under <site-packages>/cmeel.prefix.

    Located through the installed distribution's file list (importlib.metadata), then the
    interpreter's purelib directory (sysconfig); fails (never skips) with the reason if absent.
    """
    wanted = (ERD_ROBOTS / relative).as_posix()
    candidates = []
    try:
        dist = importlib.metadata.distribution("example-robot-data")
        candidates += [Path(dist.locate_file(f)) for f in (dist.files or ()) if f.as_posix() == wanted]
    except importlib.metadata.PackageNotFoundError:
        pass
    candidates.append(Path(sysconfig.get_paths()["purelib"]) / wanted)
    for path in candidates:
        if path.is_file():
            return path
    pytest.fail(f"example-robot-data file {wanted} not found (looked in {[str(c) for c in candidates]}); "
                f"install the test extras: pip install -e '.[test]'")


def solo12() -> pin.Model:
    """Solo12 quadruped (example-robot-data) on a free-flyer: nq = 19, nv = 18."""
    path = erd_robot_file("solo_description/robots/solo12.urdf")
    return pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())


def random_configuration(model: pin.Model, rng: np.random.Generator, box: float = 2.0) -> np.ndarray:
    """pin.randomConfiguration with finite bounds (|translation| <= box m) where the model's are not.

    Free-flyer and planar translations have limits +-DBL_MAX in Pinocchio, for which
    randomConfiguration returns inf; their rotation parts are sampled uniformly by Pinocchio
    regardless of the bounds. Pinocchio draws from its own generator, seeded here from rng.
    """
    lo, hi = model.lowerPositionLimit.copy(), model.upperPositionLimit.copy()
    big = ~np.isfinite(lo) | (np.abs(lo) > 1e300) | ~np.isfinite(hi) | (np.abs(hi) > 1e300)
    lo[big], hi[big] = -box, box
    pin.seed(int(rng.integers(2**31 - 1)))
    return pin.randomConfiguration(model, lo, hi)
