"""Only what pyproject.toml cannot say: install every robots/<name>/ folder as data under
<prefix>/share/lagrangian-zoo/robots/<name>/ (lagrangian_zoo.paths.robots_dir finds it there), so a
new mechanism's folder is shipped without editing any build file."""
from pathlib import Path

from setuptools import setup

ROBOTS = Path(__file__).resolve().parent / "robots"
setup(data_files=[(f"share/lagrangian-zoo/robots/{d.name}", [f"robots/{d.name}/{f.name}" for f in sorted(d.iterdir())
                                                             if f.is_file()])
                  for d in sorted(ROBOTS.iterdir()) if d.is_dir()])
