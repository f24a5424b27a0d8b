"""Build the documentation site (mkdocs-material + mkdocstrings + mkdocs-jupyter; `pip install -e ".[docs]"`).

    python scripts/build_docs.py                 # -> site/index.html (open it in a browser, no server needed)
    python scripts/build_docs.py --out /tmp/site --no-execute   # notebooks without running them (faster)

Everything the site shows is generated here from the sources, in a temporary folder (nothing but
the output folder is written):
  index.md                 the zoo at a glance: one picture per mechanism (matplotlib, its visual
                           shapes at the initial state of its default scenario), name, DOF, root joint
  mechanisms/<name>.md     its model card (robots/<name>/README.md), with its picture, how to load it,
                           what its MJCF export leaves out, and its default scenario's replay embedded
  replays/<name>.html      that replay (lagrangian_zoo.replay: one self-contained page, offline)
  notebooks/<name>.ipynb   executed here (nbclient) with their outputs, rendered by mkdocs-jupyter
  cli.md                   every subcommand's --help, from the argparse parser
  api/<module>.md          the Python API from the docstrings (mkdocstrings), one page per module
  changelog.md, citing.md  CHANGELOG.md, CITATION.cff
The build runs ``mkdocs build --strict``: any warning (a broken link, a missing page) fails it.
Links that would leave the repository (web addresses, paths outside it) are written as text.
"""
from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import lagrangian_zoo as lz  # noqa: E402
from lagrangian_zoo.atomic import atomic_output, write_text  # noqa: E402
from lagrangian_zoo.mechanisms import get  # noqa: E402

# modules documented in the API reference: every public module of the package except the CLI
# (its own page) and the mechanism modules (their model cards)
SKIP_MODULES = ("lagrangian_zoo.cli", "lagrangian_zoo.mechanisms", "lagrangian_zoo.__main__")
REPLAY_MAX_S = 10.0   # the embedded replays show at most this much of the scenario [s]
REPLAY_MAX_STEPS = 5_000   # a scenario needing more steps than this is not replayed in the docs (build time)


def replay_choice(mech):
    """(scenario, horizon [s]) of a mechanism's replay in the docs: the default scenario, else the
    passive one, a demo scenario or any other that takes at most REPLAY_MAX_STEPS steps."""
    spec = mech.spec
    names = [spec.default_scenario, "passive", *spec.demo_scenarios, *spec.scenarios]
    for name in dict.fromkeys(n for n in names if n in spec.scenarios):
        sc = spec.scenario(name, mech)
        horizon = min(sc.t_final, REPLAY_MAX_S)
        if horizon / sc.dt <= REPLAY_MAX_STEPS:
            return name, horizon
    sc = spec.scenario(spec.default_scenario, mech)
    return spec.default_scenario, min(sc.t_final, REPLAY_MAX_STEPS * sc.dt)


# -------------------------------------------------------------------------------------------------
# pictures
# -------------------------------------------------------------------------------------------------

def mechanism_picture(mech, q, path, size=(4.0, 3.2)):
    """Draw the visual shapes of ``mech`` at configuration ``q`` (matplotlib 3-D, world z up) to ``path``."""
    import matplotlib
    matplotlib.use("Agg")
    import coal
    import matplotlib.pyplot as plt
    import numpy as np
    import pinocchio as pin
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    model = mech.model
    data = model.createData()
    gmodel = pin.buildGeomFromUrdfString(model, mech.urdf, pin.GeometryType.VISUAL)
    gdata = gmodel.createData()
    pin.updateGeometryPlacements(model, data, gmodel, gdata, q)
    fig = plt.figure(figsize=size)
    ax = fig.add_subplot(projection="3d")
    points = []
    th = np.linspace(0, 2 * np.pi, 24)
    for go, M in zip(gmodel.geometryObjects, gdata.oMg):
        g, R, c = go.geometry, M.rotation, M.translation
        color = tuple(np.clip(go.meshColor, 0, 1))
        faces = []
        if isinstance(g, (coal.Cylinder, coal.Capsule)):
            r, h = g.radius, g.halfLength
            ring = np.stack([r * np.cos(th), r * np.sin(th)], axis=1)
            bottom = [R @ np.array([x, y, -h]) + c for x, y in ring]
            top = [R @ np.array([x, y, h]) + c for x, y in ring]
            faces += [[bottom[i], bottom[i + 1], top[i + 1], top[i]] for i in range(len(th) - 1)]
            faces += [bottom, top]
        elif isinstance(g, coal.Box):
            hx, hy, hz = g.halfSide
            corners = np.array([[sx * hx, sy * hy, sz * hz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
            P = corners @ R.T + c
            for idx in ((0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)):
                faces.append([P[i] for i in idx])
        elif isinstance(g, coal.Sphere):
            u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 16), np.linspace(0, np.pi, 9))
            X = g.radius * np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)], axis=-1) + c
            for i in range(X.shape[0] - 1):
                for j in range(X.shape[1] - 1):
                    faces.append([X[i, j], X[i, j + 1], X[i + 1, j + 1], X[i + 1, j]])
        else:
            continue
        ax.add_collection3d(Poly3DCollection(faces, facecolor=color, edgecolor=(0, 0, 0, 0.08), linewidth=0.2))
        points += [p for f in faces for p in f]
    if points:
        P = np.array(points)
        lo, hi = P.min(axis=0), P.max(axis=0)
        span = np.maximum(hi - lo, 0.08 * (hi - lo).max() + 1e-6)   # true proportions, no flat axis
        mid = (lo + hi) / 2
        ax.set_xlim(mid[0] - span[0] / 2, mid[0] + span[0] / 2)
        ax.set_ylim(mid[1] - span[1] / 2, mid[1] + span[1] / 2)
        ax.set_zlim(mid[2] - span[2] / 2, mid[2] + span[2] / 2)
        ax.set_box_aspect(span, zoom=0.95)
    ax.view_init(elev=20, azim=-55)
    ax.set_proj_type("ortho")
    ax.set_axis_off()
    fig.subplots_adjust(0, 0, 1, 1)
    with np.errstate(over="ignore", invalid="ignore"):   # mplot3d's projection of far-off axis ticks
        with atomic_output(path) as fh:
            fig.savefig(fh, format="png", dpi=110, transparent=False, facecolor="white")
    plt.close(fig)


# -------------------------------------------------------------------------------------------------
# pages
# -------------------------------------------------------------------------------------------------

LINK = re.compile(r"(?<!!)\[([^\]]+)\]\(([^)\s]+)\)")
IMAGE = re.compile(r"!\[([^\]]*)\]\(([^)\s]+)\)")


def local_links(text: str, allowed: set[str]) -> str:
    """Keep links to anchors and to pages of the site; write any other link (a web address, a path
    outside the site) as its text followed by the target in code."""
    def fix(m):
        label, target = m.group(1), m.group(2)
        if target.startswith("#") or target.split("#")[0] in allowed:
            return m.group(0)
        return f"{label} (`{target}`)"
    return LINK.sub(fix, text)


def plain_brackets(text: str) -> str:
    """``[a][b]`` in a card's prose is notation (matrices, products of rotations), not a reference
    link: escaped outside code so that Markdown and mkdocs-autorefs leave it as written."""
    out, fenced = [], False
    for line in text.split("\n"):
        if line.lstrip().startswith("```"):
            fenced = not fenced
        if not fenced and "][" in line:
            parts = re.split(r"(`[^`]*`|!?\[[^\]]+\]\([^)\s]+\))", line)   # code spans and real links kept
            line = "".join(p if i % 2 else p.replace("[", "\\[").replace("]", "\\]") for i, p in enumerate(parts))
        out.append(line)
    return "\n".join(out)


def card_images(text: str, folder: Path, dest: Path, prefix: str) -> str:
    """Images of a model card that are files of its robots/<name>/ folder: copied beside the page
    (``dest``, linked as ``prefix/<file>``); any other image is written as its caption and target."""
    def fix(m):
        caption, target = m.group(1), m.group(2)
        source = (folder / target).resolve()
        if "://" not in target and source.is_file() and source.is_relative_to(folder.resolve()):
            dest.mkdir(parents=True, exist_ok=True)
            shutil.copy(source, dest / source.name)
            return f"![{caption}]({prefix}/{source.name})"
        return f"{caption or 'image'} (`{target}`)"
    return IMAGE.sub(fix, text)


def initial_configuration(mech):
    sc = mech.spec.scenario(mech.spec.default_scenario, mech)
    return mech.to_model(sc.p0, sc.pd0)[0]


def mechanism_page(name, mech, exp, card_text, has_notebook, replay_scenario) -> str:
    spec = mech.spec
    lines = [f"**{spec.title}** · `{name}` · nq = {mech.model.nq}, nv = {mech.model.nv} · root joint: "
             f"{spec.root_joint or 'fixed base'} · actuated: {', '.join(f'`{j}`' for j in spec.actuated) or 'none'}",
             "", f"![{name}](../img/{name}.png){{ width=320 }}",
             "", "```python", "import lagrangian_zoo as lz",
             f'mech = lz.load("{name}")          # Pinocchio model, validated',
             "robot = mech.robot_wrapper()   # pinocchio.RobotWrapper (MeshcatVisualizer-ready)",
             "urdf = mech.yourdfpy()         # yourdfpy.URDF",
             "mj = mech.mujoco()             # mujoco.MjModel (MJCF export)",
             "```", "", f"`lagrangian-zoo export {name} --format mjcf -o {name}.xml` writes its MJCF."]
    if exp.omitted or exp.approximated:
        lines += ["", "??? note \"What the MJCF export leaves out or says differently\""]
        lines += [f"    - left out: {s}" for s in exp.omitted] + [f"    - differently: {s}" for s in exp.approximated]
    else:
        lines += ["", "Its MJCF says the whole model: MuJoCo integrates the same equations."]
    which = "the default scenario" if replay_scenario == spec.default_scenario else "the scenario"
    lines += ["", f"**Replay** of {which} `{replay_scenario}` (at most {REPLAY_MAX_S:g} s; an offline page; "
              f"[open it alone](../replays/{name}.html)):", "",
              f'<iframe src="../replays/{name}.html" width="100%" height="420" style="border:1px solid #ddd"></iframe>',
              ""]
    if has_notebook:
        lines += [f"Notebook: [{name}](../notebooks/{name}.ipynb) (executed when the site was built).", ""]
    lines += ["---", ""]
    # the card: its own title becomes the page title; the rest as written
    card = re.sub(r"^# .*\n", "", card_text, count=1)
    lines.append(card)
    return "\n".join(lines)


def home_page(rows) -> str:
    lines = ["# lagrangian-zoo", "",
             "A zoo of classical underactuated mechanisms, each described once in xacro/URDF, simulated with "
             "Pinocchio, and checked term by term against the closed-form Lagrangian equations printed in the "
             "papers that introduced them, errata included.", "",
             "## The zoo at a glance", "", '<div class="grid cards" markdown>', ""]
    for name, title, mech in rows:
        lines += [f"-   [![{name}](img/{name}.png){{ width=260 }}](mechanisms/{name}.md)", "",
                  f"    **[{name}](mechanisms/{name}.md)**: {title}  ",
                  f"    nv = {mech.model.nv}, root joint: {mech.spec.root_joint or 'fixed base'}", ""]
    lines += ["</div>", "",
              "## Start", "", "```bash", 'python3 -m pip install -e ".[test]"', "lagrangian-zoo list",
              "lagrangian-zoo demo --out demo_out", "```", "",
              "Next: a [mechanism's page](mechanisms/" + rows[0][0] + ".md), the [command line](cli.md), "
              "the [Python API](api/index.md), the [notebooks](notebooks/" + rows[0][0] + ".ipynb).", "",
              "## This site", "",
              "Built by `python scripts/build_docs.py` (tools: `pip install -e \".[docs]\"`); open `site/index.html` "
              "in a browser: every page, picture, notebook and replay is a local file, no server or network "
              "needed.", ""]
    return "\n".join(lines)


def cli_page() -> str:
    from lagrangian_zoo.cli import build_parser
    os.environ["COLUMNS"] = "100"   # argparse wraps at the terminal width: fixed for a stable page
    parser = build_parser()
    lines = ["# Command line", "", "`lagrangian-zoo COMMAND ...` (also `python3 -m lagrangian_zoo`). Generated from "
             "the argparse parser. Bad input stops with one line naming the bad value and what is allowed, "
             "exit status 2.", "", "```text", parser.format_help().rstrip(), "```", ""]
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    for name, p in sub.choices.items():
        lines += [f"## {name}", "", "```text", p.format_help().rstrip(), "```", ""]
    return "\n".join(lines)


def api_modules() -> list[str]:
    import lagrangian_zoo
    out = ["lagrangian_zoo"]
    for info in pkgutil.walk_packages(lagrangian_zoo.__path__, "lagrangian_zoo."):
        name = info.name
        if any(name == s or name.startswith(s + ".") for s in SKIP_MODULES):
            continue
        if any(part.startswith("_") for part in name.split(".")[1:]):
            continue
        out.append(name)
    return sorted(out)


def api_pages(src: Path) -> list:
    (src / "api").mkdir()
    nav = []
    index = ["# Python API", "", "Generated from the docstrings (mkdocstrings). Units are SI; conventions are in each "
             "docstring. One page per module:", ""]
    for mod in api_modules():
        importlib.import_module(mod)   # a module that does not import fails the build here, clearly
        page = f"api/{mod}.md"
        write_text(src / page, f"# `{mod}`\n\n::: {mod}\n")
        index.append(f"- [`{mod}`]({mod}.md)")
        nav.append({mod: page})
    write_text(src / "api" / "index.md", "\n".join(index) + "\n")
    return [{"Overview": "api/index.md"}, *nav]


def citing_page() -> str:
    cff = (ROOT / "CITATION.cff").read_text()
    lines = ["# Citing", "", "The citation metadata of lagrangian-zoo is `CITATION.cff` at the top of the repository:",
             "", "```yaml", cff.rstrip(), "```", "",
             "Cite also the paper and the parameter set of each mechanism you use (their licences are in each "
             "model card):", ""]
    for name in lz.list_mechanisms():
        citation = getattr(get(name), "citation", None)
        text = citation.text() if citation is not None and hasattr(citation, "text") else get(name).paper
        lines.append(f"- [{name}](mechanisms/{name}.md): {text}")
    return "\n".join(lines) + "\n"


# -------------------------------------------------------------------------------------------------
# notebooks
# -------------------------------------------------------------------------------------------------

def execute_notebook(path: Path, dest: Path, workdir: Path, timeout=600):
    import nbformat
    from nbclient import NotebookClient
    nb = nbformat.read(path, as_version=4)
    env_before = dict(os.environ)
    # the inline backend: figures become image outputs of the executed notebook (Agg drew none)
    os.environ.update(ZOO_NOTEBOOK_OUT=str(workdir), MPLBACKEND="module://matplotlib_inline.backend_inline",
                      PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    try:
        NotebookClient(nb, timeout=timeout, kernel_name="python3",
                       resources={"metadata": {"path": str(workdir)}}).execute()
    finally:
        os.environ.clear()
        os.environ.update(env_before)
    nbformat.write(nb, dest)


# -------------------------------------------------------------------------------------------------
# the build
# -------------------------------------------------------------------------------------------------

def mkdocs_config(src: Path, site: Path, nav: list) -> dict:
    return {
        "site_name": "lagrangian-zoo",
        "site_description": "Classical underactuated mechanisms: URDF, Pinocchio, cross-checks against their papers",
        "docs_dir": str(src), "site_dir": str(site),
        "use_directory_urls": False,          # pages as files: the site opens from the disk
        "strict": True,
        "theme": {"name": "material", "font": False,   # no web fonts: the site works offline
                  "features": ["navigation.sections", "content.code.copy"]},
        "extra": {"generator": False},
        "markdown_extensions": ["tables", "admonition", "pymdownx.details", "attr_list", "md_in_html",
                                "pymdownx.superfences", {"toc": {"permalink": True}}],
        "plugins": [
            # no "offline" plugin: it loads a script from the web (iframe-worker); the search box then
            # needs the site served over http (python -m http.server), every other page opens from disk
            "search",
            {"mkdocstrings": {"handlers": {"python": {
                "paths": [str(ROOT)],
                "options": {"extensions": [f"{ROOT / 'scripts' / 'docs_griffe.py'}:PlainDocstrings"],
                            "docstring_style": None, "show_source": False, "members_order": "source",
                            "filters": ["!^_"], "show_root_heading": False, "heading_level": 2,
                            "show_signature_annotations": True, "separate_signature": True,
                            "show_submodules": False,
                            "merge_init_into_class": True}}}}},
            {"mkdocs-jupyter": {"execute": False, "include_source": True, "include_requirejs": False}},
        ],
        "validation": {"omitted_files": "warn", "absolute_links": "warn", "unrecognized_links": "warn",
                       "anchors": "warn"},
        "nav": nav,
    }


def build(out: Path, execute: bool = True, quiet: bool = False, executor=None) -> dict:
    """Generate the sources in a temporary folder and build the site into ``out`` (only ``out`` is
    written); returns timings [s], the page list and mkdocs' log. ``executor(path, dest, workdir)``
    writes the executed notebook ``path`` to ``dest`` (default: ``execute_notebook``; the tests pass
    one that reuses the executions the conformance suite does anyway)."""
    import tempfile

    out = Path(out).resolve()
    if out.exists():
        if not (out / "index.html").is_file() and any(out.iterdir()):
            raise SystemExit(f"{out} exists and is not a site built here; give another --out")
        shutil.rmtree(out)
    with tempfile.TemporaryDirectory(prefix="zoo_docs_") as tmp:
        return _build(Path(tmp), out, execute, quiet, executor or execute_notebook)


def _build(tmp: Path, out: Path, execute: bool, quiet: bool, executor) -> dict:
    import yaml

    from lagrangian_zoo.mjcf import export_mjcf
    from lagrangian_zoo.replay import write_replay
    src = tmp / "docs"
    for d in ("img", "mechanisms", "replays", "notebooks"):
        (src / d).mkdir(parents=True)
    timings = {}
    t0 = time.perf_counter()
    names = lz.list_mechanisms()
    rows = []
    notebooks = {p.stem: p for p in sorted((ROOT / "notebooks").glob("*.ipynb"))}
    allowed = {f"../notebooks/{n}.ipynb" for n in notebooks}
    for name in names:
        mech = lz.load(name)
        spec = get(name)
        mechanism_picture(mech, initial_configuration(mech), src / "img" / f"{name}.png")
        replay_scenario, horizon = replay_choice(mech)
        traj = lz.run_scenario(mech, replay_scenario, t_final=horizon)
        write_replay(traj, src / "replays" / f"{name}.html", fps=25, mech=mech)
        exp = export_mjcf(mech)
        card_path = ROOT / "robots" / name / "README.md"
        card = card_path.read_text() if card_path.is_file() else \
            f"# {name}\n\n(No model card yet: robots/{name}/README.md is missing.)\n"
        card = card_images(card, card_path.parent, src / "mechanisms" / f"{name}_files", f"{name}_files")
        page = mechanism_page(name, mech, exp, plain_brackets(local_links(card, allowed)), name in notebooks,
                              replay_scenario)
        write_text(src / "mechanisms" / f"{name}.md", page)
        rows.append((name, spec.title, mech))
    timings["mechanisms"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    work = tmp / "notebook_out"
    work.mkdir()
    for path in notebooks.values():
        if execute:
            executor(path, src / "notebooks" / path.name, work)
        else:
            shutil.copy(path, src / "notebooks" / path.name)
    timings["notebooks"] = time.perf_counter() - t0
    write_text(src / "index.md", home_page(rows))
    write_text(src / "cli.md", cli_page())
    write_text(src / "changelog.md", local_links((ROOT / "CHANGELOG.md").read_text(), set()))
    write_text(src / "citing.md", citing_page())
    nav = [{"Home": "index.md"},
           {"Mechanisms": [{n: f"mechanisms/{n}.md"} for n in names]},
           {"Notebooks": [{n: f"notebooks/{n}.ipynb"} for n in notebooks]},
           {"Command line": "cli.md"},
           {"Python API": api_pages(src)},
           {"Changelog": "changelog.md"}, {"Citing": "citing.md"}]
    config = tmp / "mkdocs.yml"
    write_text(config, yaml.safe_dump(mkdocs_config(src, out, nav), sort_keys=False))
    t0 = time.perf_counter()
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1",
           "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    res = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-f", str(config)]
                         + (["-q"] if quiet else []), capture_output=True, text=True, env=env, cwd=tmp)
    timings["mkdocs"] = time.perf_counter() - t0
    if res.returncode != 0:
        raise SystemExit(f"mkdocs build --strict failed:\n{res.stdout[-4000:]}\n{res.stderr[-6000:]}")
    # mkdocs' 404 page is for a web server (its links are absolute from the server's root); the site
    # is opened from the disk, where it would be the one page linking outside itself
    (out / "404.html").unlink(missing_ok=True)
    pages = sorted(p.relative_to(out).as_posix() for p in out.rglob("*.html")
                   if p.relative_to(out).parts[0] not in ("assets", "search"))
    return {"timings": timings, "pages": pages, "site": out, "log": res.stderr}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(ROOT / "site"), help="output folder (default: site/ in the checkout)")
    parser.add_argument("--no-execute", action="store_true", help="render the notebooks without running them")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    info = build(Path(args.out), execute=not args.no_execute)
    print("\n".join(info["pages"]))
    t = info["timings"]
    print(f"built {len(info['pages'])} pages in {time.perf_counter() - start:.1f} s "
          f"(mechanisms {t['mechanisms']:.1f} s, notebooks {t['notebooks']:.1f} s, mkdocs {t['mkdocs']:.1f} s); "
          f"open {info['site'] / 'index.html'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
