"""Where the model sources live.

The robots/ folder sits beside the package in the source tree (the layout of robot_descriptions and
MuJoCo Menagerie: one folder per model). A wheel installs it as data under
<prefix>/share/lagrangian-zoo/robots. ``LAGRANGIAN_ZOO_ROBOTS`` overrides both.
``LAGRANGIAN_ZOO_REPO`` names another source tree (robots/, notebooks/, README.md), e.g. a copy in
which a test registers a mechanism of its own.
"""
import os
import sysconfig
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
REPO_DIR = PACKAGE_DIR.parent


def installed_robots_dir() -> Path:
    return Path(sysconfig.get_path("data")) / "share" / "lagrangian-zoo" / "robots"


def repo_dir() -> Path:
    """The source tree: ``LAGRANGIAN_ZOO_REPO`` if set, else the folder that holds the package."""
    env = os.environ.get("LAGRANGIAN_ZOO_REPO")
    return Path(env) if env else REPO_DIR


def notebooks_dir() -> Path:
    return repo_dir() / "notebooks"


def readme_path() -> Path:
    return repo_dir() / "README.md"


def robots_dir() -> Path:
    env = os.environ.get("LAGRANGIAN_ZOO_ROBOTS")
    if env:
        return Path(env)
    source = repo_dir() / "robots"
    return source if source.is_dir() else installed_robots_dir()
