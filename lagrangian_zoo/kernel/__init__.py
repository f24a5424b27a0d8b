"""The compiled RK4 kernel: ``simulate`` and ``simulate_batch``'s fixed-step loop in C++.

The Python RK4 loop spends ~10 us of interpreter and numpy overhead per stage; Pinocchio's ABA on a
3-dof arm costs ~0.7 us. ``rk4_kernel.cpp`` runs the same Runge-Kutta-Munthe-Kaas step (the same
chart, friction law, work integrals and divergence test as ``simulate``) with Pinocchio's C++ ABA,
``integrate`` and ``dIntegrate``, and OpenMP over a batch's trajectories, so no Python runs per step.

Build. Compiled once per machine with the system C++ compiler against the headers the ``pin`` wheel
ships (its ``include/pinocchio``, Boost, and Eigen from ``cmeel-eigen``), linked to the wheel's
``libpinocchio_default`` (the same compiled ABA as the Python bindings, so the two paths agree to
round-off). The CMake config the wheel ships was tried first: its ``find_dependency(urdfdom_headers)``
fails (the wheel does not ship urdfdom_headers), and the kernel needs none of it, so the compiler is
called directly with the compile definitions of that config. The shared library is cached in
``$LAGRANGIAN_ZOO_CACHE`` (default ``$XDG_CACHE_HOME/lagrangian-zoo``, else ``~/.cache/lagrangian-zoo``),
keyed by the source, the pin version and prefix and the flags (not the compiler, so a built kernel is
found once the compiler is gone), with a JSON manifest beside it (size, SHA-256, compiler) that is
checked before every load; one lock per key. A build takes 1-2 min of CPU and says so on its own lines.

When it is used. ``LAGRANGIAN_ZOO_KERNEL``: ``auto`` (default: build on first need, then use; on any
failure, say why once and use the Python path), ``off`` (never), ``require`` (fail if unavailable).
A plant is eligible when it is a plain ``Plant`` (ABA + viscous + regularised Coulomb friction)
whose force elements, velocity constraints and prescribed motion all have a compiled description
(``elements.py``: JointSpring, SpringDamper, EndStop, Bushing, GroundContact, a mechanism's element
with ``kernel_item``, RollingWheel, PrescribedMotion), with inputs held over each step (schedules,
zero-order holds). ``eligible`` names what is missing otherwise, and that plant runs the Python
path. Before a model is used, its rebuilt C++ copy must give the Python model's ABA at random
states to 1e-12 relative (else the Python path is used, and the reason given).

Modules: ``cache.py`` (the library's name, folder and manifest), ``building.py`` (the build under
its lock), ``model.py`` (the C++ copy of a model and its ``rk4`` / ``rhs`` calls), ``elements.py``
(the plant's components as data); this module holds the mode, the loaded library and eligibility.
"""
from __future__ import annotations

import contextlib
import ctypes
import os
import sys
import threading
import warnings
import weakref
from pathlib import Path

import numpy as np

from ..errors import ZooError
from .building import BUILD_TIMEOUT, build, stopwatch  # noqa: F401 - the kernel's public names
from .cache import (ABI_VERSION, DEFINES, FLAGS, SOURCE, _lock_path, _sha256, cache_dir, command,  # noqa: F401
                    compiler, library_path, manifest_path, pin_prefix, verify)
from .elements import describe, prescribed_table  # noqa: F401 - the kernel's plant descriptions
from .model import AXIS_KINDS, KIND_CODES, HeldSegments, Model  # noqa: F401

MODES = ("auto", "off", "require")
# trajectory-steps per kernel call (~2 s at the kernel's speed): simulate and the batch engine split
# longer runs, so that Ctrl-C, SIGTERM and progress reports are acted on between calls
CHUNK = 500_000

_lock = threading.Lock()
# plant -> (dynamic signature, kernel Model): kept outside the Plant so that a Plant still pickles and
# deep-copies (process and Dask sweeps send plants to workers); entries go with their plant
_models: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()
_state: dict = {}   # process-wide: the loaded library, or the reason it is unavailable


_override: list = []   # modes pushed by ``using`` (innermost last)


@contextlib.contextmanager
def using(value: str):
    """Run a block with the kernel mode ``value`` (e.g. "off": time the Python path in one process)."""
    if value not in MODES:
        raise ZooError(f"kernel mode {value!r} is not allowed; use one of {', '.join(MODES)}")
    _override.append(value)
    try:
        yield
    finally:
        _override.pop()


def mode() -> str:
    if _override:
        return _override[-1]
    value = os.environ.get("LAGRANGIAN_ZOO_KERNEL", "auto").strip().lower() or "auto"
    if value not in MODES:
        raise ZooError(f"LAGRANGIAN_ZOO_KERNEL = {value!r} is not allowed; use one of {', '.join(MODES)}")
    return value


def _announce(text: str) -> None:
    """A status line of its own on stderr (tqdm.write: never glued to a progress bar)."""
    try:
        from tqdm import tqdm
        tqdm.write(text, file=sys.stderr)
    except ImportError:
        print(text, file=sys.stderr, flush=True)
    sys.stderr.flush()


def _load(path: Path):
    lib = ctypes.CDLL(str(path))
    if lib.lz_abi_version() != ABI_VERSION:
        raise ZooError(f"the kernel at {path} has ABI {lib.lz_abi_version()}, expected {ABI_VERSION}")
    P, I, D = ctypes.c_void_p, ctypes.c_int, ctypes.c_double
    lib.lz_new.restype = P
    lib.lz_new.argtypes = [I] + [P] * 7 + [I, P, I]
    lib.lz_free.argtypes = [P]
    lib.lz_aba.argtypes = [P] * 5
    lib.lz_rk4.restype = I
    lib.lz_rk4.argtypes = ([P, I, I] + [P] * 4 + [I, P, I, P, I, P, I] + [P, I, P, I, I, P] + [I, P, P, I]
                           + [P] * 5 + [D, P, P, I])
    lib.lz_rhs.restype = I
    lib.lz_rhs.argtypes = [P, I, P, P, D, P, I, P, I, P, I, P, I, P, I, P, I, I, P, P, P, P, P, I]
    return lib


SYMBOLS = ("lz_abi_version", "lz_new", "lz_free", "lz_sizes", "lz_aba", "lz_rk4")


def _load_checked(path: Path):
    """``_load`` of a library that ``build`` verified, refused (ZooError) if it is not the kernel: a
    library that dlopen refuses or that lacks the kernel's entry points (another library under its name)."""
    reason = verify(path)
    if reason is not None:
        raise ZooError(reason)
    try:
        lib = ctypes.CDLL(str(path))
    except OSError as exc:
        raise ZooError(f"the library {path} does not load: {exc}") from None
    missing = [name for name in SYMBOLS if not hasattr(lib, name)]
    if missing:
        raise ZooError(f"the library {path} is not the RK4 kernel: it lacks {', '.join(missing)} "
                       f"(`lagrangian-zoo kernel build --force` rebuilds it)")
    try:
        return _load(path)
    except AttributeError as exc:
        raise ZooError(f"the library {path} is not the RK4 kernel: {exc}") from None


def library():
    """The loaded kernel library, or None (mode off, or unavailable in auto: the reason is warned once)."""
    m = mode()
    if m == "off":
        return None
    with _lock:
        if "lib" not in _state and "error" not in _state:
            try:
                _state["lib"] = _load_checked(build(log=_announce))
            except (ZooError, OSError) as exc:
                _state["error"] = str(exc)
                if m == "auto":
                    warnings.warn(f"the compiled RK4 kernel is unavailable, using the Python path: {exc}",
                                  stacklevel=3)
    if "error" in _state and m == "require":
        raise ZooError(f"LAGRANGIAN_ZOO_KERNEL=require but the kernel is unavailable: {_state['error']}")
    return _state.get("lib")


def status() -> dict:
    """What ``lagrangian-zoo kernel`` reports: mode, cache path, built or not, last error."""
    out = {"mode": mode(), "cache": str(cache_dir())}
    try:
        path = library_path()
        damaged = verify(path) if path.exists() else None
        out.update(library=str(path), built=path.is_file() and damaged is None)
        if damaged:
            out["damaged"] = damaged + " (rebuilt on next use, or `lagrangian-zoo kernel build`)"
    except ZooError as exc:
        out.update(library=None, built=False, error=str(exc))
    if "error" in _state:
        out["error"] = _state["error"]
    return out


def eligible(plant) -> str | None:
    """None when the kernel can integrate this plant, else why not (one line): a component without
    a compiled description (``elements.describe``), exact stick-slip friction, an unknown joint kind."""
    from ..plant import Plant
    from .elements import reason
    if type(plant) is not Plant:
        return f"a {type(plant).__name__}, not a plain Plant"
    why = reason(plant)
    if why is not None:
        return why
    if plant.coulomb != "regularised" and plant.exact_coulomb:
        return "exact stick-slip Coulomb friction"
    bad = sorted({j.shortname() for j in plant.model.joints[1:]} - set(KIND_CODES))
    if bad:
        return f"joints of kind {', '.join(bad)}"
    return None


def why_not(plant, inputs_hold: bool = True) -> str:
    """Why ``for_plant`` gives no kernel for this plant (one line, for the result's "path")."""
    if mode() == "off":
        return "LAGRANGIAN_ZOO_KERNEL=off"
    if not inputs_hold:
        return "inputs not held over each step"
    why = eligible(plant)
    if why is not None:
        return f"not eligible for the compiled kernel: {why}"
    if _state.get("error"):
        return f"the compiled kernel is unavailable: {_state['error']}"
    return "the compiled kernel's copy of the model failed its check"


def for_plant(plant, inputs_hold: bool = True):
    """The checked kernel model of a plant (cached on the plant), or None when the kernel is off,
    unavailable, or the plant or inputs are not eligible (the Python path is then used)."""
    if mode() == "off" or not inputs_hold or eligible(plant) is not None:
        return None
    from ..joints import dynamic_signature
    key = dynamic_signature(plant.model)     # a model edited in place gets a new copy
    cached = _models.get(plant)
    if cached is not None and cached[0] == key:
        return cached[1]
    lib = library()
    if lib is None:
        return None
    try:
        km = Model(lib, plant.model)
    except ZooError as exc:
        if mode() == "require":
            raise
        warnings.warn(f"compiled RK4 kernel not used for this plant: {exc}", stacklevel=3)
        km = None
    _models[plant] = (key, km)
    return km


def friction_arrays(plant):
    """(damping (nv,), coulomb (nv,) or None, v_eps) as the Plant's friction law uses them."""
    if not plant.friction:
        return np.zeros(plant.nv), None, plant.v_eps
    return plant._damping, plant._coulomb, plant.v_eps
