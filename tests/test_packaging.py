"""A wheel carries the model sources, and the library finds them without a source tree."""
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

from lagrangian_zoo import list_mechanisms, paths

REPO = Path(__file__).resolve().parent.parent


def test_wheel_ships_every_model(tmp_path):
    # build from a copy: setuptools builds in-tree and would leave build/ in the checkout
    src = tmp_path / "src"
    shutil.copytree(REPO, src, ignore=shutil.ignore_patterns(".git", "build", "*.egg-info", "__pycache__", "demo_out",
                                                              "notebook_out", ".*_cache"))
    res = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q",
                          "-w", str(tmp_path), str(src)], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr[-2000:]
    (wheel,) = tmp_path.glob("lagrangian_zoo-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    for mech in list_mechanisms():
        for f in (REPO / "robots" / mech).iterdir():
            assert any(n.endswith(f"share/lagrangian-zoo/robots/{mech}/{f.name}") for n in names), f
    assert any(n.endswith("share/lagrangian-zoo/robots/common/macros.xacro") for n in names)


def test_robots_dir_falls_back_to_the_installed_copy(tmp_path, monkeypatch):
    monkeypatch.delenv("LAGRANGIAN_ZOO_ROBOTS", raising=False)
    assert paths.robots_dir() == REPO / "robots"               # source tree first
    monkeypatch.setattr(paths, "REPO_DIR", tmp_path)            # as in site-packages: no robots/ beside
    assert paths.robots_dir() == paths.installed_robots_dir()
    monkeypatch.setenv("LAGRANGIAN_ZOO_ROBOTS", str(tmp_path))
    assert paths.robots_dir() == tmp_path
