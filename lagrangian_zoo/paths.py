"""Where the model sources live.

The robots/ folder sits beside the package in the source tree (the layout of robot_descriptions and
MuJoCo Menagerie: one folder per model). A wheel installs it as data under
<prefix>/share/lagrangian-zoo/robots. ``LAGRANGIAN_ZOO_ROBOTS`` overrides both.
"""
import os
import sysconfig
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
REPO_DIR = PACKAGE_DIR.parent


def installed_robots_dir() -> Path:
    return Path(sysconfig.get_path("data")) / "share" / "lagrangian-zoo" / "robots"


def robots_dir() -> Path:
    env = os.environ.get("LAGRANGIAN_ZOO_ROBOTS")
    if env:
        return Path(env)
    source = REPO_DIR / "robots"
    return source if source.is_dir() else installed_robots_dir()
