"""Validation of a model on load: the URDF by yourdfpy, the inertias by physics.

A rigid body's inertia about its centre of mass must be symmetric positive definite and its
principal moments must satisfy the triangle inequality (I1 + I2 >= I3 for every permutation);
otherwise no mass distribution has it. A named model variant may deliberately reproduce a paper's
simplification (e.g. a pendulum whose only inertia is about its pivot axis): its links are listed
in ``allow`` and are then only required to be positive semi-definite.
"""
from __future__ import annotations

import hashlib
import importlib.metadata
import io
import os
from pathlib import Path

import numpy as np
import pinocchio as pin

from .errors import ModelError

# Relative slack for the triangle inequality and definiteness: the URDF stores decimal text and
# xacro computes inertias in floating point, so exact equality (a thin rod, a flat plate) must pass.
INERTIA_RTOL = 1e-9


def validated_dir() -> Path:
    """Where the URDF texts yourdfpy has accepted are remembered: one empty file per text, named by
    its SHA-256 and yourdfpy's version, under ``$LAGRANGIAN_ZOO_CACHE`` (default
    ``$XDG_CACHE_HOME/lagrangian-zoo``, else ``~/.cache/lagrangian-zoo``), as the kernel's cache."""
    if os.environ.get("LAGRANGIAN_ZOO_CACHE"):
        return Path(os.environ["LAGRANGIAN_ZOO_CACHE"]).expanduser() / "validated-urdf"
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "lagrangian-zoo" / "validated-urdf"


def _validated_mark(urdf: str) -> Path | None:
    """The file that marks ``urdf`` as accepted by this yourdfpy version; None without yourdfpy."""
    try:
        version = importlib.metadata.version("yourdfpy")
    except importlib.metadata.PackageNotFoundError:
        return None
    digest = hashlib.sha256(urdf.encode("utf-8")).hexdigest()
    return validated_dir() / f"{digest}-yourdfpy-{version}"


def validate_urdf_text(urdf: str, name: str = "model") -> None:
    """Parse and validate the URDF with yourdfpy (strict handler: any schema error fails).

    A text yourdfpy (this version) has accepted once is remembered on disk (``validated_dir``) and
    not parsed again: importing yourdfpy imports trimesh, scipy and networkx (~1 s of CPU), which
    was most of ``lagrangian-zoo urdf NAME``. The text is the whole input of the check, so the
    verdict is the same; a rejected text is never remembered."""
    mark = _validated_mark(urdf)
    if mark is not None and mark.is_file():
        return
    _validate_with_yourdfpy(urdf, name)
    if mark is not None:
        try:  # an empty file: creating it is atomic, so concurrent loads cannot see half of it
            mark.parent.mkdir(parents=True, exist_ok=True)
            mark.touch()
        except OSError:  # a read-only cache only costs the parse next time
            pass


def _validate_with_yourdfpy(urdf: str, name: str) -> None:
    import yourdfpy

    try:
        robot = yourdfpy.URDF.load(io.StringIO(urdf), build_scene_graph=False, load_meshes=False)
    except Exception as exc:  # yourdfpy raises lxml / its own errors
        raise ModelError(f"URDF of {name} does not parse: {exc}") from None
    if not robot.validate():
        errors = "; ".join(str(e) for e in getattr(robot, "_errors", [])) or "see yourdfpy"
        raise ModelError(f"URDF of {name} is invalid: {errors}")


def validate_finite_numbers(urdf: str, name: str = "model") -> None:
    """Every numeric attribute of the URDF is finite: parameters that overflow in xacro's
    expressions (a length of 1e308 squared) would give 'inf'/'nan' text, which Pinocchio rejects
    with messages of its own on stderr, or accepts as garbage."""
    import xml.etree.ElementTree as ET

    try:
        root = ET.fromstring(urdf)
    except ET.ParseError as exc:
        raise ModelError(f"URDF of {name} does not parse: {exc}") from None
    parents = {child: parent for parent in root.iter() for child in parent}
    for elem in root.iter():
        for attr, text in elem.attrib.items():
            for token in text.split():
                try:
                    x = float(token)
                except ValueError:
                    continue
                if not np.isfinite(x):
                    where, up = [], elem
                    while up is not None and up is not root:
                        where.append(up.get("name") or up.tag)
                        up = parents.get(up)
                    raise ModelError(f"URDF of {name}: {'/'.join(reversed(where))} {attr}={text!r} is not finite")


def check_inertia(link: str, mass: float, inertia: np.ndarray, semidefinite_ok: bool = False) -> None:
    """Raise ModelError if (mass, rotational inertia about the COM) is not physical."""
    if not np.isfinite(mass) or mass <= 0.0:
        raise ModelError(f"link {link!r}: mass {mass!r} kg is not allowed; a link's mass must be > 0")
    inertia = np.asarray(inertia, dtype=float)
    if not np.all(np.isfinite(inertia)):
        raise ModelError(f"link {link!r}: inertia has non-finite entries: {inertia.tolist()}")
    scale = max(np.abs(inertia).max(), np.finfo(float).tiny)
    if np.abs(inertia - inertia.T).max() > INERTIA_RTOL * scale:
        raise ModelError(f"link {link!r}: inertia is not symmetric: {inertia.tolist()}")
    eig = np.linalg.eigvalsh(inertia)
    floor = -INERTIA_RTOL * scale if semidefinite_ok else INERTIA_RTOL * scale
    if eig.min() < floor:
        kind = "positive semi-definite" if semidefinite_ok else "positive definite"
        if eig.min() > 0:   # positive, but beyond the round-off of the largest: not a matter of sign
            raise ModelError(
                f"link {link!r}: inertia principal moments {eig.tolist()} kg m^2 are positive but span more than "
                f"1/{INERTIA_RTOL:g} (the smallest is below the round-off of the largest); give moments of "
                f"comparable size (a huge length or mass parameter gives such a link)")
        raise ModelError(
            f"link {link!r}: inertia principal moments {eig.tolist()} kg m^2 are not {kind}")
    if semidefinite_ok:
        return
    a, b, c = eig
    if a + b < c * (1.0 - INERTIA_RTOL):
        raise ModelError(
            f"link {link!r}: principal moments {eig.tolist()} kg m^2 violate the triangle "
            f"inequality ({a:.6g} + {b:.6g} < {c:.6g}); no rigid body has this inertia")


def validate_inertias(model: pin.Model, allow: frozenset[str] = frozenset()) -> None:
    """Check every body of a Pinocchio model (the universe, index 0, excluded).

    ``allow``: link names of a named paper-assumption variant (see module docstring).
    Pinocchio merges links attached by fixed joints into their parent body, so the check is on the
    bodies that actually move.
    """
    for jid in range(1, model.njoints):
        inertia = model.inertias[jid]
        # name the body by the first link frame attached to this joint
        link = next((f.name for f in model.frames if f.parentJoint == jid and f.type == pin.FrameType.BODY),
                    model.names[jid])
        check_inertia(link, float(inertia.mass), np.array(inertia.inertia), semidefinite_ok=link in allow)


# A mass matrix whose smallest eigenvalue is below this fraction of its largest is singular to
# working precision: its inverse (ABA) amplifies round-off by more than 1e12.
MASS_MATRIX_RCOND = 1e-12


def validate_mass_matrix(model: pin.Model, n_random: int = 3, seed: int = 0) -> None:
    """Refuse a model whose mass matrix M(q) is singular at the neutral configuration or at a few
    seeded random ones: some motion would then meet no inertia (a joint moving only bodies with no
    mass or no inertia about its axis) and every integrator would return inf or garbage.

    The ModelError names the joints that the null motion moves (components of its eigenvector
    above 10 % of the largest) and the configuration."""
    data = model.createData()
    rng = np.random.default_rng(seed)  # a local generator: no global state touched
    configs = [pin.neutral(model)] + [pin.integrate(model, pin.neutral(model), rng.uniform(-np.pi, np.pi, model.nv))
                                      for _ in range(n_random)]
    for q in configs:
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        if not np.all(np.isfinite(M)):
            raise ModelError(f"mass matrix has non-finite entries at q = {np.round(q, 4).tolist()}")
        eig, vec = np.linalg.eigh(M)
        if eig[0] <= MASS_MATRIX_RCOND * max(eig[-1], np.finfo(float).tiny):
            from .simulate import velocity_names  # here only: simulate imports scipy (~0.3 s)
            null = np.abs(vec[:, 0])
            joints = [n for n, x in zip(velocity_names(model), null) if x > 0.1 * null.max()]
            raise ModelError(f"the mass matrix is singular at q = {np.round(q, 4).tolist()} (smallest eigenvalue "
                             f"{eig[0]:.3g}, largest {eig[-1]:.3g}): motion of {', '.join(joints)} meets no inertia; "
                             "give the bodies these joints move a mass and an inertia about their axes")
