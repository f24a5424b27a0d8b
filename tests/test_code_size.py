"""Size rules of the package (issue 23): no module over 400 lines and no function over 60 lines,
unless the code says why where it is long.

A module states its reason with a comment line ``# why long: ...`` among its first 40 lines; a
function with ``# why long: ...`` on one of the three lines above its ``def`` (decorators
included) or among the first five lines of its body. The reason is for a reader (one table of
printed terms, one C-ABI call that takes every array); the test only checks that one is written.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "lagrangian_zoo"
MODULE_LINES = 400
FUNCTION_LINES = 60
MARK = "# why long:"


def _files():
    return sorted(ROOT.rglob("*.py"))


def _has_mark(lines, start, stop):
    return any(MARK in line.lower() for line in lines[max(start, 0):stop])


def _long_functions(path: Path):
    lines = path.read_text().splitlines()
    for node in ast.walk(ast.parse("\n".join(lines))):
        if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            continue
        length = node.end_lineno - node.lineno + 1
        top = min([node.lineno] + [d.lineno for d in node.decorator_list])
        if length > FUNCTION_LINES and not (_has_mark(lines, top - 4, top)
                                            or _has_mark(lines, node.lineno, node.lineno + 5)):
            yield f"{path}:{node.lineno} {node.name} ({length} lines)"


@pytest.mark.parametrize("path", _files(), ids=lambda p: str(p.relative_to(ROOT)))
def test_module_size(path):
    lines = path.read_text().splitlines()
    assert len(lines) <= MODULE_LINES or _has_mark(lines, 0, 40), (
        f"{path.relative_to(ROOT.parent)} has {len(lines)} lines (> {MODULE_LINES}): split it by job, "
        f"or say why in a '{MARK}' comment")


def test_function_size():
    long = [f for p in _files() for f in _long_functions(p)]
    assert not long, (f"functions over {FUNCTION_LINES} lines without a '{MARK}' comment:\n  "
                      + "\n  ".join(long))


def test_the_rule_catches_a_long_function(tmp_path):
    """The checker itself: a 61-line function fails, the same with a reason passes."""
    body = "\n".join(f"    x{i} = {i}" for i in range(FUNCTION_LINES))
    bad = tmp_path / "bad.py"
    bad.write_text(f"def f():\n{body}\n")
    assert len(list(_long_functions(bad))) == 1
    good = tmp_path / "good.py"
    good.write_text(f"def f():\n    {MARK} one table\n{body}\n")
    assert not list(_long_functions(good))
