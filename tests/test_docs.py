"""The documentation site (scripts/build_docs.py) builds in mkdocs' strict mode (any warning fails),
with a page per mechanism, the notebooks executed, the CLI and API references, an embedded replay,
and no link or resource that leaves the site (it opens from the disk, offline)."""
import re
import tomllib
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlparse

import pytest

import lagrangian_zoo as lz

REPO = Path(__file__).resolve().parent.parent


class _Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.links = []

    def handle_starttag(self, tag, attrs):
        for key, value in attrs:
            if key in ("href", "src") and value:
                self.links.append((tag, key, value))


@pytest.fixture(scope="module")
def site(tmp_path_factory, executed_notebook, memoised_run_scenario, share_runs):
    """The notebooks executed by conftest's ``executed_notebook`` (the build's own ``execute_notebook``,
    once per session: the conformance suite's notebook checks reuse the executions); the replays' runs
    (each mechanism's default or a demo scenario, whole) from conftest's memoised run_scenario, as the
    demo command's test makes them."""
    from scripts.build_docs import build
    out = tmp_path_factory.mktemp("docs") / "site"
    with pytest.MonkeyPatch.context() as mp:
        share_runs(mp, memoised_run_scenario)
        info = build(out, execute=True, quiet=True, executor=executed_notebook)
    print(f"docs: {len(info['pages'])} pages, timings {info['timings']}")
    return info


@pytest.mark.slow
@pytest.mark.parametrize("path", sorted((REPO / "notebooks").glob("*.ipynb")), ids=lambda p: p.stem)
def test_every_notebook_shows_a_figure(path, executed_notebook):
    """The docs build executes each notebook with the inline backend: its figures are image outputs
    (issue 22: with MPLBACKEND=Agg the five executed notebooks held none, and the twip page showed
    `<matplotlib.legend.Legend at 0x...>` where the figure eight belongs)."""
    import nbformat
    nb = nbformat.read(executed_notebook(path), as_version=4)
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", ())]
    images = [o for o in outputs if "image/png" in o.get("data", {})]
    assert images, f"{path.stem}: no figure among the executed notebook's {len(outputs)} outputs"
    reprs = [o["data"]["text/plain"] for o in outputs if "image/png" not in o.get("data", {})
             and re.match(r"<matplotlib\.\S+ (at|object at) 0x", o.get("data", {}).get("text/plain", ""))]
    assert not reprs, f"{path.stem}: a matplotlib object's repr where its figure belongs: {reprs}"


@pytest.mark.slow
def test_site_builds_strict_with_every_page(site):
    out = site["site"]
    pages = set(site["pages"])
    for name in lz.list_mechanisms():
        assert f"mechanisms/{name}.html" in pages
        html = (out / "mechanisms" / f"{name}.html").read_text()
        card = (REPO / "robots" / name / "README.md").read_text()     # the conformance suite requires it
        for heading in re.findall(r"^## (.+)$", card, re.M):          # every section of the card
            assert _text(heading) in _text(html), (name, heading)
        assert f'src="../replays/{name}.html"' in html                 # the replay, embedded
        assert (out / "replays" / f"{name}.html").read_text().count("MeshCat.Viewer") >= 1
        assert (out / "img" / f"{name}.png").stat().st_size > 1000
        assert f"mechanisms/{name}.html" in (out / "index.html").read_text()
        assert f"img/{name}.png" in (out / "index.html").read_text()
    for nb in sorted((REPO / "notebooks").glob("*.ipynb")):
        html = (out / "notebooks" / f"{nb.stem}.html").read_text()
        assert "data:image/png;base64" in html, f"{nb.stem}: no executed output (plots) in the page"
        assert "matplotlib.legend.Legend at 0x" not in html, f"{nb.stem}: a repr where the figure belongs"
    cli = (out / "cli.html").read_text()
    from lagrangian_zoo.cli import COMMANDS, build_parser
    parser = build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    assert len(sub.choices) == len(COMMANDS)
    for command in sub.choices:
        assert f'id="{command}"' in cli or f">{command}<" in cli, command
    assert (out / "api" / "lagrangian_zoo.mjcf.html").is_file()
    assert "export_mjcf" in (out / "api" / "lagrangian_zoo.mjcf.html").read_text()


@pytest.mark.slow
def test_no_link_leaves_the_site(site):
    """Every href/src of every page is relative, stays inside the site and names a file that exists;
    no web address, absolute path or file: URL (the repository's pages link only to themselves)."""
    out = site["site"].resolve()
    bad = []
    for page in out.rglob("*.html"):
        parser = _Links()
        parser.feed(page.read_text(encoding="utf-8"))
        for _tag, _key, value in parser.links:
            url = urlparse(value)
            if url.scheme == "data" or value.startswith("#"):
                continue
            if url.scheme or url.netloc or value.startswith("/"):
                bad.append((page.relative_to(out), value))
                continue
            target = (page.parent / unquote(url.path)).resolve()
            if not target.is_relative_to(out) or not target.exists():
                bad.append((page.relative_to(out), value))
    assert bad == [], sorted(set(v for _, v in bad))[:20]


def test_docs_tools_are_an_extra_not_runtime_dependencies():
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    runtime = " ".join(project["dependencies"]).lower()
    docs = project["optional-dependencies"]["docs"]
    assert {re.split(r"[<>=\[]", d)[0] for d in docs} >= {"mkdocs", "mkdocs-material", "mkdocstrings",
                                                         "mkdocs-jupyter"}
    for d in docs:
        assert re.split(r"[<>=\[]", d)[0] not in runtime


def test_docstring_escaping_keeps_text_as_written():
    """The API pages' docstring filter (scripts/docs_griffe.py): Markdown's special characters are
    escaped outside code, indented blocks become code."""
    import markdown

    from scripts.docs_griffe import plain_text_markdown
    text = "M a = tau - h + A^T lambda, [a][b] 2*m3*l3*x <prefix>/share `keep *this*`\n\n    [M  A^T] [a]"
    html = markdown.markdown(plain_text_markdown(text), extensions=["fenced_code"])
    assert "[a][b] 2*m3*l3*x &lt;prefix&gt;/share" in html
    assert "<code>keep *this*</code>" in html
    assert "<pre><code" in html and "[M  A^T] [a]" in html


def _text(s: str) -> str:
    """Words only (HTML tags, entities and Markdown marks removed), for "this heading is on the page"."""
    s = re.sub(r"<[^>]+>", " ", s)
    s = re.sub(r"&[a-z#0-9]+;", " ", s)
    return " ".join(re.findall(r"[A-Za-z0-9]+", s))


def test_card_links_and_images_stay_in_the_site(tmp_path):
    """A model card's web links become text; its images of its own folder are copied beside the page;
    other images become text (scripts/build_docs.py)."""
    from scripts.build_docs import card_images, local_links
    folder = tmp_path / "robots" / "toy"
    folder.mkdir(parents=True)
    (folder / "plot.png").write_bytes(b"\x89PNG")
    text = "[paper](http://example.org/x) [here](#licences) ![study](plot.png) ![gone](../other.png)"
    out = card_images(text, folder, tmp_path / "site" / "toy_files", "toy_files")
    out = local_links(out, set())
    assert out == "paper (`http://example.org/x`) [here](#licences) ![study](toy_files/plot.png) gone (`../other.png`)"
    assert (tmp_path / "site" / "toy_files" / "plot.png").read_bytes() == b"\x89PNG"


def test_bracket_notation_in_cards_is_not_a_link():
    """[theta][phi][psi] (a product of rotations in a card) renders as written, not as a reference."""
    import markdown

    from scripts.build_docs import plain_brackets
    html = markdown.markdown(plain_brackets("eq. 7: [θ][φ][ψ], `[a][b]`, [a link](x.md)"))
    assert "[θ][φ][ψ]" in html and "<code>[a][b]</code>" in html and '<a href="x.md">a link</a>' in html


def test_contributing_lists_the_conformance_checks():
    """CONTRIBUTING.md's table "What the conformance suite demands" names exactly the checks that
    tests/test_zoo_conformance.py documents (and, by its own test, runs), in the same order."""
    suite = (REPO / "tests" / "test_zoo_conformance.py").read_text()
    doc = suite.split('"""')[1]
    documented = re.findall(r"^  (\w+) {2,}", doc, re.M)
    text = (REPO / "CONTRIBUTING.md").read_text()
    section = text.split("## What the conformance suite demands", 1)[1].split("\n## ", 1)[0]
    rows = [line.split("|")[1].strip() for line in section.splitlines() if line.startswith("| ")]
    assert rows[0] == "check" and rows[1:] == documented, (rows, documented)
