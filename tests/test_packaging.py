"""A wheel carries the model sources, and the library finds them without a source tree."""
import shutil
import subprocess
import sys
import zipfile

import pytest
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


def _venv_python(tmp_path, name):
    """A fresh virtual environment that sees this interpreter's installed packages (the dependencies)
    through a .pth that adds their folders after its own: lagrangian_zoo comes from what is installed
    into it. (Not --system-site-packages: when the tests run in a virtual environment, as .ci/run
    does, that would be the base interpreter's packages, without the dependencies.)"""
    import site
    env_dir = tmp_path / name
    subprocess.run([sys.executable, "-m", "venv", str(env_dir)], check=True)
    python = env_dir / "bin" / "python"
    purelib = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                             check=True, capture_output=True, text=True).stdout.strip()
    folders = [f for f in [*site.getsitepackages(), site.getusersitepackages()] if Path(f).is_dir()]
    # addsitedir also runs their .pth files (cmeel's, which puts Pinocchio on the path); they come after
    # the venv's own site-packages, so the copy installed there is the one imported (asserted)
    Path(purelib, "_zoo_test_dependencies.pth").write_text(
        "".join(f"import site; site.addsitedir({f!r})\n" for f in folders))
    return python


SMOKE = ("import lagrangian_zoo as lz, importlib.metadata as md, pathlib, sys; "
         "assert pathlib.Path(lz.__file__).is_relative_to(sys.prefix), lz.__file__; "
         "assert md.version('lagrangian-zoo') == lz.__version__; "
         "from lagrangian_zoo import kernel; assert kernel.SOURCE.is_file(), 'the kernel source is not installed'; "
         "m = lz.load('rotary_pendulum'); t = lz.run_scenario(m, t_final=0.05); "
         "print(lz.__version__, len(t), m.mjcf().exact)")


def _clean_env():
    import os
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)        # the tests run with PYTHONPATH=<checkout>: not for the installed copy
    env.pop("LAGRANGIAN_ZOO_ROBOTS", None)
    return env


@pytest.mark.slow
@pytest.mark.parametrize("how", ["wheel", "pip install ."])
def test_installed_copy_works_from_any_folder(tmp_path, how):
    """A built wheel, and `pip install .` (non-editable), each into a fresh virtual environment, import,
    load a model and run a scenario from an unrelated folder, the CLI included; the installed
    metadata's version is lagrangian_zoo.__version__ (the version's one place)."""
    src = tmp_path / "src"
    shutil.copytree(REPO, src, ignore=shutil.ignore_patterns(".git", "build", "*.egg-info", "__pycache__", "demo_out",
                                                              "notebook_out", ".*_cache", "site"))
    python = _venv_python(tmp_path, "venv")
    if how == "wheel":
        subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path), str(src)],
                       check=True, capture_output=True)
        (target,) = tmp_path.glob("lagrangian_zoo-*.whl")
        import lagrangian_zoo
        assert target.name.startswith(f"lagrangian_zoo-{lagrangian_zoo.__version__}-")
    else:
        target = src
    res = subprocess.run([str(python), "-m", "pip", "install", "--no-deps", "-q", str(target)],
                         capture_output=True, text=True, env=_clean_env())
    assert res.returncode == 0, res.stderr[-2000:]
    shutil.rmtree(src)                       # nothing may depend on the source tree
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    res = subprocess.run([str(python), "-c", SMOKE], cwd=elsewhere, capture_output=True, text=True, env=_clean_env())
    assert res.returncode == 0, res.stderr[-2000:]
    cli = python.parent / "lagrangian-zoo"
    res = subprocess.run([str(cli), "export", "rotary_pendulum", "-f", "mjcf", "-o", "r.xml"], cwd=elsewhere,
                         capture_output=True, text=True, env=_clean_env())
    assert res.returncode == 0, res.stderr[-2000:]
    assert (elsewhere / "r.xml").is_file()


def test_version_has_one_place():
    """pyproject.toml reads the version from lagrangian_zoo.__version__; CITATION.cff and the
    changelog's latest release repeat it."""
    import re

    import lagrangian_zoo
    pyproject = (REPO / "pyproject.toml").read_text()
    assert 'dynamic = ["version"]' in pyproject
    assert 'version = { attr = "lagrangian_zoo.__version__" }' in pyproject
    assert not re.search(r'^version\s*=', pyproject.split("[project.optional-dependencies]")[0], re.M)
    cff = (REPO / "CITATION.cff").read_text()
    assert re.search(r'^version:\s*"?([^"\n]+)"?$', cff, re.M).group(1) == lagrangian_zoo.__version__
    for key in ("cff-version:", "message:", "title:", "authors:", "license:"):
        assert re.search(rf"^{key}", cff, re.M), key
    releases = re.findall(r"^## \[(\d[^\]]*)\]", (REPO / "CHANGELOG.md").read_text(), re.M)
    assert releases and releases[0] == lagrangian_zoo.__version__


def test_every_model_card_states_the_licence_of_its_sources():
    """Each card has a '## Licences' table: what (parameter values, model files...), its source,
    that source's licence (or that none is stated), as robots/rotary_pendulum/README.md does."""
    for name in list_mechanisms():
        card = (REPO / "robots" / name / "README.md").read_text()
        hint = (f"robots/{name}/README.md: add a '## Licences' section, a table | what | source | licence | "
                f"with a row per parameter set (see robots/rotary_pendulum/README.md)")
        assert "\n## Licences\n" in card, hint
        section = card.split("\n## Licences\n", 1)[1].split("\n## ", 1)[0]
        assert "| what | source | licence |" in section and section.count("\n|") >= 3, hint


def test_minimum_versions_file_pins_every_floor():
    """ci/min-versions.txt (the minimum-versions check, scripts/check_min_versions.sh) pins every
    runtime dependency of pyproject.toml at exactly the floor of its range, and nothing else but
    the test tools the check's subset needs (pinned at their floors in the test extra)."""
    import re
    import tomllib
    root = Path(__file__).resolve().parents[1]
    project = tomllib.loads((root / "pyproject.toml").read_text())["project"]

    def floors(reqs):
        out = {}
        for r in reqs:
            name = re.match(r"[A-Za-z0-9_.-]+", r).group(0)
            m = re.search(r">=\s*([0-9][0-9.]*)", r)
            assert m, f"{r!r} has no lower bound: the minimum-versions check needs one"
            out[name] = m.group(1)
        return out
    runtime, test = floors(project["dependencies"]), floors(project["optional-dependencies"]["test"])
    pins = dict(re.match(r"([A-Za-z0-9_.-]+)==(\S+)", line).groups()
                for line in (root / "ci" / "min-versions.txt").read_text().splitlines()
                if line.strip() and not line.startswith("#"))

    def same(pin, floor):      # 4.1.0 pins the floor 4.1
        a, b = pin.split("."), floor.split(".")
        return a[:len(b)] == b and all(x == "0" for x in a[len(b):])
    for name, floor in runtime.items():
        assert name in pins and same(pins[name], floor), f"{name}: pinned {pins.get(name)}, floor {floor}"
    for name in set(pins) - set(runtime):
        assert name in test and same(pins[name], test[name]), f"{name}: pinned {pins[name]}, floor {test.get(name)}"
