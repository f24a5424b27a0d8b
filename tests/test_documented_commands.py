"""Every `lagrangian-zoo` command quoted in README.md and the model cards (robots/*/README.md) is a
command the CLI accepts, and every command line of their fenced blocks runs (issue 22: the twip card
quoted `replay twip drive -o out/`, which argparse refuses).

Two levels:
- every quoted command (fenced-block lines and inline `lagrangian-zoo ...` code spans) parses with
  the CLI's own parser: its subcommand exists, each --flag it names is one of that subcommand's
  options, and its minimal form (optional [...] parts left out) has the arguments it needs (an
  inline span of the subcommand alone, `lagrangian-zoo modes`, names it in prose: only its existence
  is checked);
- every fenced-block line runs as a subprocess in one temporary folder per Markdown file, in the
  order the file gives them (a replay reads the trajectory the line before wrote), exits 0 and
  writes the files it names (-o, --plot). ``RUN_AS`` lists the lines run differently, each with why;
- every ```python block runs as printed in a temporary folder.
"""
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from lagrangian_zoo.cli import build_parser

ROOT = Path(__file__).resolve().parents[1]
DOCS = [ROOT / "README.md", *sorted((ROOT / "robots").glob("*/README.md"))]
PROGRAM = "lagrangian-zoo"

SWEEP = ("sweep twip_extender --scenario balance_recovery --vary cv=0:0.4:5 --metric max_abs --plot-metric "
         "max_abs_theta1 --backend processes -o s.csv")
# Lines of fenced blocks not run as written in the suite, and how they are run instead (why):
RUN_AS = {
    # the whole demo runs every scenario of every mechanism for minutes; its pieces (simulate, replay,
    # plots) run below and in test_cli.py, so here only its options are checked
    "demo --out demo_out": ["demo", "--help"],
    # bench times both engines on large batches (minutes); --quick is its own short mode for tests
    "bench": ["bench", "--quick"],
    # the 5 balance_recovery runs of the sweep take 4 s of simulated time each (13 min of CPU on a
    # loaded 2-core machine); 0.5 s shows the same command path (processes backend, metric, plot)
    SWEEP: [*shlex.split(SWEEP), "--t-final", "0.5", "--no-progress"],
    # building the kernel is the session fixture's job (tests/conftest.py); `kernel` shows its status
    "kernel": ["kernel"],
}
# lines that take tens of seconds even so: run only in the full suite
SLOW = {"check twip", "controllability twip --json", "bench", "critical-speed rail_vehicle --conicity 0.15 "
        "--plot damping.png", "critical-speed rail_vehicle --conicity 0.2 --plot damping.png", SWEEP}


def _strip_comment(line: str) -> str:
    return re.sub(r"\s+#.*$", "", line).strip()


def quoted_commands(path: Path):
    """(kind, line number, command after the program name) of every quoted command: "block" for a
    line of a fenced block, "inline" for an inline code span."""
    out, fenced = [], False
    for n, line in enumerate(path.read_text().splitlines(), 1):
        if line.lstrip().startswith("```"):
            fenced = not fenced
            continue
        if fenced:
            text = _strip_comment(line)
            if text.startswith(PROGRAM + " "):
                out.append(("block", n, text[len(PROGRAM):].strip()))
            continue
        for span in re.findall(r"`([^`]+)`", line):
            if span.startswith(PROGRAM + " "):
                out.append(("inline", n, span[len(PROGRAM):].strip()))
    return out


def minimal(command: str) -> str:
    """The command with its optional parts ([--json], [--animate N -o mode.html]) left out."""
    while re.search(r"\[[^\[\]]*\]", command):
        command = re.sub(r"\s*\[[^\[\]]*\]", "", command)
    return command.strip()


ALL = [(p.relative_to(ROOT).as_posix(), kind, n, cmd) for p in DOCS for kind, n, cmd in quoted_commands(p)]
BLOCKS = [(doc, n, cmd) for doc, kind, n, cmd in ALL if kind == "block"]


def test_the_docs_quote_commands():
    """The extraction finds what the files hold (a broken extractor would make the tests below vacuous)."""
    readme = [cmd for doc, _, _, cmd in ALL if doc == "README.md"]
    assert any(c.startswith("simulate rotary_pendulum") for c in readme)
    assert len(BLOCKS) >= 15 and {doc for doc, *_ in ALL} >= {"README.md", "robots/twip/README.md"}


def _subparser(name: str):
    parser = build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    return sub.choices.get(name)


@pytest.mark.parametrize("doc,kind,line,command", ALL, ids=[f"{d}:{n}" for d, _, n, _ in ALL])
def test_quoted_command_parses(doc, kind, line, command):
    words = shlex.split(minimal(command))
    sub = _subparser(words[0])
    assert sub is not None, f"{doc}:{line}: no subcommand {words[0]!r}"
    known = {s for a in sub._actions for s in a.option_strings}
    named = set(re.findall(r"(?<![\w-])(--?[a-z][\w-]*)", command.replace("[", " ").replace("]", " ")))
    assert named <= known, f"{doc}:{line}: {command!r} names options {sorted(named - known)} that {words[0]} lacks"
    if kind == "inline" and len(words) == 1:  # prose naming the subcommand (`lagrangian-zoo modes`), not a command
        return
    try:
        build_parser().parse_args(words)
    except SystemExit as exc:
        pytest.fail(f"{doc}:{line}: `{PROGRAM} {command}` is refused by the parser (exit {exc.code})")


def _outputs(args):
    """Files the command says it writes: the values of -o/--output/--plot/--out (folders for --out)."""
    return [args[i + 1] for i, a in enumerate(args[:-1]) if a in ("-o", "--output", "--plot")]


def _args(command: str) -> list:
    return RUN_AS.get(minimal(command), shlex.split(minimal(command)))


def _run(doc, line, command, folder):
    args = _args(command)
    r = subprocess.run([sys.executable, "-m", "lagrangian_zoo", *args], cwd=folder, capture_output=True,
                       text=True, timeout=900)
    assert r.returncode == 0, f"{doc}:{line}: `{PROGRAM} {' '.join(args)}` exit {r.returncode}: {r.stderr[-800:]}"
    for out in _outputs(args):
        assert (folder / out).exists(), f"{doc}:{line}: `{PROGRAM} {' '.join(args)}` did not write {out}"


@pytest.fixture(scope="module")
def workdirs():
    return {}


@pytest.mark.parametrize("doc,line,command", [
    pytest.param(d, n, c, marks=[pytest.mark.slow] if minimal(c) in SLOW else [], id=f"{d}:{n}")
    for d, n, c in BLOCKS])
def test_block_command_runs(doc, line, command, workdirs, tmp_path_factory):
    folder, done = workdirs.setdefault(doc, (tmp_path_factory.mktemp(Path(doc).parent.name or "readme"), set()))
    # a line may read what an earlier line of its file wrote (replay traj.npz): those run first,
    # whatever the selection (-k, -m "not slow") left out
    for d, n, c in BLOCKS:
        if d == doc and n < line and n not in done and _args(c)[0] in ("simulate",):
            _run(d, n, c, folder)
            done.add(n)
    _run(doc, line, command, folder)
    done.add(line)


def python_blocks(path: Path) -> list[tuple[int, str]]:
    """(first line number, source) of the ```python blocks of a Markdown file."""
    out, block, start = [], None, 0
    for n, line in enumerate(path.read_text().splitlines(), 1):
        if block is None and line.strip() == "```python":
            block, start = [], n + 1
        elif block is not None and line.strip() == "```":
            out.append((start, "\n".join(block)))
            block = None
        elif block is not None:
            block.append(line)
    return out


PY_BLOCKS = [(p.relative_to(ROOT).as_posix(), n, src) for p in DOCS for n, src in python_blocks(p)]


@pytest.mark.parametrize("doc,line,source", PY_BLOCKS, ids=[f"{d}:{n}" for d, n, _ in PY_BLOCKS])
def test_python_block_runs(doc, line, source, tmp_path):
    """The README's Python example runs as printed (in a temporary folder: it saves traj.npz)."""
    r = subprocess.run([sys.executable, "-c", source], cwd=tmp_path, capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, f"{doc}:{line}: {r.stderr[-800:]}"
    assert (tmp_path / "traj.npz").exists() or "save(" not in source


def test_the_readme_has_a_python_example():
    assert any(doc == "README.md" for doc, _, _ in PY_BLOCKS)
