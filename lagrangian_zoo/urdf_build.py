"""Build URDF text from a xacro source with arguments (the ``xacro`` package does the work)."""
from __future__ import annotations

import xml.dom.minidom
import xml.parsers.expat
from pathlib import Path

import xacro

from .errors import ModelError


def format_arg(value) -> str:
    """xacro arguments are strings; floats are written with full precision (repr)."""
    if isinstance(value, float):
        return repr(value)
    return str(value)


def build_urdf(xacro_path: str | Path, args: dict | None = None) -> str:
    """Process ``xacro_path`` with ``args`` (name -> value) and return the URDF as text.

    Raises ModelError naming the file for a missing file, malformed XML or a xacro error.
    """
    path = Path(xacro_path)
    if not path.is_file():
        raise ModelError(f"xacro file not found: {path}")
    mappings = {k: format_arg(v) for k, v in (args or {}).items()}
    try:
        doc = xacro.process_file(str(path), mappings=mappings)
    except xml.parsers.expat.ExpatError as exc:
        raise ModelError(f"malformed xacro {path}: {exc}") from None
    except xacro.XacroException as exc:
        raise ModelError(f"xacro could not process {path}: {_one_line(exc)}") from None
    except Exception as exc:  # xacro raises bare NameError/SyntaxError for bad ${} expressions
        raise ModelError(f"xacro could not process {path}: {type(exc).__name__}: {_one_line(exc)}") from None
    return strip_generated_banner(doc)


def _one_line(exc) -> str:
    return "; ".join(part.strip() for part in str(exc).splitlines() if part.strip())


def strip_generated_banner(doc: xml.dom.minidom.Document) -> str:
    """Pretty URDF text without xacro's banner comment, which embeds the caller's path and would
    make the committed URDF differ between checkouts."""
    for node in list(doc.childNodes):
        if node.nodeType == node.COMMENT_NODE:
            doc.removeChild(node)
    return doc.toprettyxml(indent="  ")
