"""A griffe extension for the API pages (scripts/build_docs.py): lagrangian-zoo's docstrings are plain
text (ASCII matrices, ``*`` for products, ``<name>`` placeholders), not Markdown. Outside backtick
spans and indented blocks, the characters Markdown would act on are escaped, so every docstring
shows as written and none can break the strict build."""
from __future__ import annotations

import re

import griffe

_SPECIAL = re.compile(r"([\\\[\]*_<>])")
_TICKS = re.compile(r"(``?[^`]+``?)")


def _escape_line(line: str) -> str:
    parts = _TICKS.split(line)
    out = []
    for i, part in enumerate(parts):
        if i % 2:                          # a backtick span: Markdown shows it literally already
            out.append(part)
        else:
            out.append(_SPECIAL.sub(lambda m: {"<": "&lt;", ">": "&gt;"}.get(m.group(1), "\\" + m.group(1)), part))
    return "".join(out)


def plain_text_markdown(text: str) -> str:
    """Markdown that renders ``text`` as written: escaped prose, indented blocks (after a blank
    line) as code, and the ``>>>`` examples as code."""
    lines, out, in_code = text.splitlines(), [], False
    for line in lines:
        code = line.startswith("    ") or line.startswith(">>>") or line.startswith("...")
        if code and not in_code:
            out += ["", "```text"]
            in_code = True
        elif not code and in_code and line.strip():
            out += ["```", ""]
            in_code = False
        out.append(line if in_code else _escape_line(line))
    if in_code:
        out.append("```")
    return "\n".join(out)


class PlainDocstrings(griffe.Extension):
    def on_instance(self, *, obj, **kwargs) -> None:
        if obj.docstring is not None and not getattr(obj.docstring, "_zoo_plain", False):
            obj.docstring.value = plain_text_markdown(obj.docstring.value)
            obj.docstring._zoo_plain = True
