"""Where the model sources live.

The robots/ folder sits beside the package in the source tree (the layout of robot_descriptions and
MuJoCo Menagerie: one folder per model). ``LAGRANGIAN_ZOO_ROBOTS`` overrides it.
"""
import os
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
REPO_DIR = PACKAGE_DIR.parent


def robots_dir() -> Path:
    env = os.environ.get("LAGRANGIAN_ZOO_ROBOTS")
    return Path(env) if env else REPO_DIR / "robots"
