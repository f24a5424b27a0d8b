"""Build URDF text from a xacro source with arguments (the ``xacro`` package does the work)."""
from __future__ import annotations

import xml.dom.minidom
import xml.parsers.expat
from pathlib import Path

import xacro

from .errors import ModelError
from .interrupts import raise_if_interrupted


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
    key = (str(path.resolve()), tuple(sorted(mappings.items())))
    hit = _BUILT.get(key)
    if hit is not None and hit[1] == _stamps(hit[2]):
        return hit[0]
    first_include = len(xacro.all_includes)
    try:
        text = _process(path, mappings)
        files = (key[0], *dict.fromkeys(str(Path(f).resolve()) for f in xacro.all_includes[first_include:]))
    finally:
        del xacro.all_includes[first_include:]     # xacro only appends to it (for its --deps output)
    if len(_BUILT) >= _BUILT_MAX:
        _BUILT.pop(next(iter(_BUILT)))
    _BUILT[key] = (text, _stamps(files), files)
    return text


# URDF text per (xacro file, arguments), kept while the file and its includes keep their contents
# (compared byte for byte: a file rewritten within the clock's tick keeps its mtime): loading one
# mechanism again (a sweep's points, a variant's reference, the tests) pays xacro's 0.1-0.3 s once
_BUILT: dict = {}
_BUILT_MAX = 64


def _stamps(files) -> tuple:
    """The contents of each file (bytes; None for a file that has gone)."""
    out = []
    for f in files:
        try:
            out.append(Path(f).read_bytes())
        except OSError:
            out.append(None)
    return tuple(out)


def _process(path: Path, mappings: dict) -> str:
    """xacro on ``path`` with string ``mappings``: the URDF text (errors as ModelError)."""
    try:
        doc = xacro.process_file(str(path), mappings=mappings)
    except xml.parsers.expat.ExpatError as exc:
        raise ModelError(f"malformed xacro {path}: {exc}") from None
    except xacro.XacroException as exc:
        raise ModelError(f"xacro could not process {path}: {_one_line(exc)}") from None
    except Exception as exc:  # xacro raises bare NameError/SyntaxError for bad ${} expressions
        # a Ctrl-C or SIGTERM inside xacro can surface as another error (xacro's handler of its own
        # KeyboardInterrupt fails with UnboundLocalError): the signal, not a bad xacro file
        raise_if_interrupted()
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


# URDF joint type of each root joint lagrangian-zoo adds (Pinocchio's URDF parser makes "planar" a
# JointModelPlanar (x, y, yaw; nq 4, nv 3) and "floating" a JointModelFreeFlyer (nq 7, nv 6))
URDF_ROOT_TYPES = {"planar": "planar", "free_flyer": "floating"}
PINOCCHIO_ROOTS = {"planar": "pin.JointModelPlanar()", "free_flyer": "pin.JointModelFreeFlyer()"}


def root_link(urdf: str) -> str:
    """The URDF's root link: the one link that is no joint's child."""
    import xml.etree.ElementTree as ET
    robot = ET.fromstring(urdf)
    children = {j.find("child").get("link") for j in robot.findall("joint")}
    roots = [link.get("name") for link in robot.findall("link") if link.get("name") not in children]
    if len(roots) != 1:
        raise ModelError(f"the URDF has {len(roots)} root links ({', '.join(roots)}); expected one")
    return roots[0]


def armature_note(armature: dict) -> str:
    """The sentence that lists what URDF cannot carry of a model's rotor inertia: ``armature``
    {joint name: value [kg m^2 or kg]} (Pinocchio's ``model.armature``, MuJoCo's joint ``armature``);
    "" when there is none."""
    if not armature:
        return ""
    items = ", ".join(f"{name} {value!r}" for name, value in armature.items())
    return (f" URDF has no rotor inertia: lagrangian-zoo's model adds armature (kg m^2) {items}; after loading, "
            f"set model.armature[model.joints[model.getJointId(name)].idx_v] = value for each.")


def with_root_joint(urdf: str, root: str | None, nq: int, nv: int, default_root: str | None,
                    armature: dict | None = None) -> str:
    """``urdf`` as a user's ``pin.buildModelFromUrdf(file)`` should load it: with ``root`` ("planar",
    "free_flyer") written into the file as a joint ``root_joint`` from a link ``world`` to the root
    link, or (None) without one, and a comment saying which root the file has and the (nq, nv) a
    loader gets. ``default_root`` is the mechanism's own root joint, named in the comment;
    ``armature`` {joint: value} the rotor inertia the file cannot carry, listed in it."""
    base = root_link(urdf)
    if root is None:
        note = (f"This URDF has no root joint: pin.buildModelFromUrdf(file) fixes link '{base}' to the world "
                f"(nq = {nq}, nv = {nv})."
                + (f" lagrangian-zoo's model adds a {default_root} root joint: pin.buildModelFromUrdf(file, "
                   f"{PINOCCHIO_ROOTS[default_root]}), or export with --root {default_root}." if default_root else ""))
        extra = ""
    else:
        note = (f"Root joint: '{root}' (URDF type {URDF_ROOT_TYPES[root]}, joint 'root_joint' from link 'world' to "
                f"'{base}'), written by lagrangian-zoo export --root {root}: pin.buildModelFromUrdf(file) gives "
                f"nq = {nq}, nv = {nv}; do not add another root joint when loading it.")
        extra = (f'  <link name="world"/>\n  <joint name="root_joint" type="{URDF_ROOT_TYPES[root]}">\n'
                 f'    <parent link="world"/>\n    <child link="{base}"/>\n    <axis xyz="0 0 1"/>\n  </joint>\n')
    note += armature_note(armature or {})
    head, sep, rest = urdf.partition("?>") if urdf.lstrip().startswith("<?xml") else ("", "", urdf)
    start = rest.index("<robot")
    end = rest.index(">", start) + 1
    body = rest[:start] + f"<!-- {note} -->\n" + rest[start:end] + "\n" + extra + rest[end:].lstrip("\n")
    return head + sep + ("\n" if sep else "") + body.lstrip("\n")
