"""Helpers shared by the subcommands: --set KEY=VALUE parsing, output paths."""
from __future__ import annotations

import argparse
import os
from pathlib import Path

from ..errors import ParameterError, ZooError


def add_set_option(parser, variant: bool = True):
    """--set KEY=VALUE (repeatable) and, unless variant=False, --variant."""
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                        help="override a parameter (SI units); repeatable, e.g. --set m3=0.05")
    if not variant:  # the cross-check compares the variants itself
        return
    action = parser.add_argument("--variant", default="consistent", help="model variant (default: consistent)")
    action.lazy_help = variant_help  # the variants are read from the specs only when help is shown


def variant_help() -> str:
    """--variant's help: each mechanism's own variants (imports the mechanism modules)."""
    from ..mechanisms import get, names
    listed = "; ".join(f"{n}: {', '.join(get(n).variants)}" for n in names())
    return f"model variant (default: consistent). Variants: {listed}"


class LazyHelpFormatter(argparse.HelpFormatter):
    """Help strings computed when help is printed (``action.lazy_help``), so that building the
    parser imports nothing heavy."""
    def _get_help_string(self, action):
        lazy = getattr(action, "lazy_help", None)
        return lazy().replace("%", "%%") if lazy else action.help


class ZooArgumentParser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        kwargs.setdefault("formatter_class", LazyHelpFormatter)
        super().__init__(*args, **kwargs)


def _key_values(items, flag: str, example: str, error=ZooError):
    """Split repeated ``flag KEY=VALUE`` arguments into (key, value) pairs."""
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise error(f"{flag} {item!r}: expected KEY=VALUE, e.g. {flag} {example}")
        yield key.strip(), value.strip()


def parse_overrides(items) -> dict:
    """--set KEY=VALUE; values are checked (number, physical) by the mechanism's parameters."""
    return dict(_key_values(items, "--set", "m3=0.05", ParameterError))


def parse_options(items) -> dict:
    """--option KEY=VALUE: a number, a comma-separated list of numbers, or text."""
    out = {}
    for key, value in _key_values(items, "--option", "torque_limits=0.1,0.1"):
        try:
            nums = [float(x) for x in value.split(",")]
            out[key] = nums if len(nums) > 1 else nums[0]
        except ValueError:
            _refuse_broken_list(key, value)
            out[key] = value
    return out


def _refuse_broken_list(key: str, value: str) -> None:
    """A comma list with some numbers is meant as numbers: ``p0=1,,2`` is refused by its bad item
    (passed on as text, it reached the scenario as the characters '1', ',', ',', '2')."""
    parts = value.split(",")
    if len(parts) < 2:
        return
    def number(x):
        try:
            float(x)
            return True
        except ValueError:
            return False
    if any(number(x) for x in parts):
        bad = next(i for i, x in enumerate(parts) if not number(x))
        raise ZooError(f"--option {key}={value}: item {bad + 1} {parts[bad].strip()!r} is not a number; a list is "
                       f"comma-separated numbers, e.g. --option {key}=0.1,0.2")


def writable_output(path: str | os.PathLike, what: str = "output") -> Path:
    """Create the parent folder of ``path`` if needed and check it is writable."""
    path = Path(path)
    parent = path.parent if str(path.parent) else Path(".")
    blocker = next((p for p in [parent, *parent.parents] if p.exists()), None)
    if blocker is not None and not blocker.is_dir():
        raise ZooError(f"cannot write {what} {path}: {blocker} is a file, not a folder")
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ZooError(f"cannot create the {what} folder {parent}: {exc.strerror or exc}") from None
    if not os.access(parent, os.W_OK):
        raise ZooError(f"the {what} folder {parent} is not writable")
    if path.is_dir():
        raise ZooError(f"{what} {path} is a folder; give a file name")
    return path


def writable_dir(path) -> Path:
    path = Path(path)
    blocker = next((p for p in [path, *path.parents] if p.exists()), None)
    if blocker is not None and not blocker.is_dir():
        raise ZooError(f"cannot use output folder {path}: {blocker} is a file, not a folder")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ZooError(f"cannot create output folder {path}: {exc.strerror or exc}") from None
    if not os.access(path, os.W_OK):
        raise ZooError(f"output folder {path} is not writable")
    return path


# what matplotlib's Agg canvas writes (FigureCanvasBase.get_supported_filetypes, matplotlib 3.x)
PLOT_FORMATS = ("png", "pdf", "svg", "svgz", "eps", "ps", "jpg", "jpeg", "tif", "tiff", "webp", "raw", "rgba",
                "pgf")


def plot_output(path, what: str = "plot") -> Path:
    """``writable_output`` for a figure whose format matplotlib writes (from the suffix), checked
    before any computation: a .txt plot would otherwise fail after the whole run, with a traceback."""
    path = writable_output(path, what)
    fmt = path.suffix.lower().lstrip(".")
    if fmt not in PLOT_FORMATS:
        raise ZooError(f"{what} {path}: {fmt or 'no suffix'!r} is not an image format; allowed: "
                       f"{', '.join('.' + f for f in PLOT_FORMATS[:6])}, ...")
    return path
