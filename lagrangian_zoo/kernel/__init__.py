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
keyed by the source, the pin version and the compiler; a build takes 1-2 min of CPU.

When it is used. ``LAGRANGIAN_ZOO_KERNEL``: ``auto`` (default: build on first need, then use; on any
failure, say why once and use the Python path), ``off`` (never), ``require`` (fail if unavailable).
A plant is eligible when it is a plain ``Plant`` (ABA + viscous + regularised Coulomb friction)
whose force elements, velocity constraints and prescribed motion all have a compiled description
(``elements.py``: JointSpring, SpringDamper, EndStop, Bushing, GroundContact, a mechanism's element
with ``kernel_item``, RollingWheel, PrescribedMotion), with inputs held over each step (schedules,
zero-order holds). ``eligible`` names what is missing otherwise, and that plant runs the Python
path. Before a model is used, its rebuilt C++ copy must give the Python model's ABA at random
states to 1e-12 relative (else the Python path is used, and the reason given).
"""
from __future__ import annotations

import contextlib
import ctypes
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import warnings
import weakref
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..errors import ZooError
from .elements import describe, prescribed_table  # noqa: F401 - the kernel's plant descriptions

SOURCE = Path(__file__).with_name("rk4_kernel.cpp")
ABI_VERSION = 2
MODES = ("auto", "off", "require")

# pinocchio's joint kinds (JointModel.shortname()) -> the kernel's codes (enum Kind in rk4_kernel.cpp)
KIND_CODES = {name: i for i, name in enumerate((
    "JointModelRX", "JointModelRY", "JointModelRZ", "JointModelRevoluteUnaligned",
    "JointModelRUBX", "JointModelRUBY", "JointModelRUBZ", "JointModelRevoluteUnboundedUnaligned",
    "JointModelPX", "JointModelPY", "JointModelPZ", "JointModelPrismaticUnaligned",
    "JointModelFreeFlyer", "JointModelPlanar", "JointModelSpherical", "JointModelSphericalZYX",
    "JointModelTranslation"))}
AXIS_KINDS = {"JointModelRevoluteUnaligned", "JointModelRevoluteUnboundedUnaligned", "JointModelPrismaticUnaligned"}

# the compile definitions of the pin wheel's CMake config (pinocchio::pinocchio_headers, _default)
DEFINES = ("BOOST_MPL_LIMIT_LIST_SIZE=30", "BOOST_MPL_LIMIT_VECTOR_SIZE=30", "BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
           "BOOST_FUSION_INVOKE_MAX_ARITY=12", "PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION", "NDEBUG")
FLAGS = ("-O3", "-std=c++17", "-fPIC", "-shared", "-fopenmp")
# trajectory-steps per kernel call (~2 s at the kernel's speed): simulate and the batch engine split
# longer runs, so that Ctrl-C, SIGTERM and progress reports are acted on between calls
CHUNK = 500_000
BUILD_TIMEOUT = 900  # [s] a loaded 2-core machine took 4 min; beyond this something is wrong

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


def cache_dir() -> Path:
    if os.environ.get("LAGRANGIAN_ZOO_CACHE"):
        return Path(os.environ["LAGRANGIAN_ZOO_CACHE"]).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "lagrangian-zoo"


def pin_prefix() -> Path:
    """The install prefix of the pin wheel (its include/pinocchio and lib/libpinocchio_default)."""
    here = Path(pin.__file__).resolve()
    for parent in here.parents:
        if (parent / "include" / "pinocchio").is_dir():
            return parent
    raise ZooError(f"the pin installation at {here.parent} ships no C++ headers (include/pinocchio)")


def _eigen_include(prefix: Path) -> Path:
    for cand in (prefix / "include" / "eigen3", Path(sys.prefix) / "include" / "eigen3", Path("/usr/include/eigen3")):
        if (cand / "Eigen" / "Core").is_file():
            return cand
    raise ZooError("no Eigen headers found (pip install cmeel-eigen, or apt install libeigen3-dev)")


def compiler() -> str:
    cxx = os.environ.get("CXX") or shutil.which("c++") or shutil.which("g++") or shutil.which("clang++")
    if not cxx or not shutil.which(cxx):
        raise ZooError("no C++ compiler found (CXX, c++, g++ or clang++)")
    return cxx


def command(output: Path) -> list[str]:
    prefix = pin_prefix()
    lib = prefix / "lib"
    return ([compiler(), *FLAGS] + [f"-D{d}" for d in DEFINES]
            + ["-I", str(prefix / "include"), "-I", str(_eigen_include(prefix)), str(SOURCE), "-o", str(output),
               f"-L{lib}", "-lpinocchio_default", f"-Wl,-rpath,{lib}"])


def library_path() -> Path:
    cxx = compiler()
    try:
        version = subprocess.run([cxx, "--version"], capture_output=True, text=True, timeout=30).stdout
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise ZooError(f"the C++ compiler {cxx} does not run: {exc}") from None
    prefix = str(pin_prefix())
    key = hashlib.sha256("\n".join([SOURCE.read_text(), pin.__version__, prefix, version,
                                    " ".join(FLAGS + DEFINES), sys.platform]).encode()).hexdigest()[:16]
    # one name per pin installation (each virtual environment links its own libpinocchio_default)
    return cache_dir() / f"lz_rk4_{_short_hash(prefix)}_{key}.so"


def _short_hash(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()[:8]


def build(force: bool = False, log=None) -> Path:
    """Compile the kernel into the cache (once; ``force`` rebuilds). Returns the library's path."""
    path = library_path()
    if path.is_file() and not force:
        return path
    path.parent.mkdir(parents=True, exist_ok=True)
    import fcntl
    lock = os.open(path.parent / ".build.lock", os.O_CREAT | os.O_RDWR, 0o644)
    try:
        fcntl.flock(lock, fcntl.LOCK_EX)           # concurrent processes build once
        return _build_locked(path, force, log)
    finally:
        os.close(lock)


def _build_locked(path, force, log):
    if path.is_file() and not force:
        return path                                # another process built it meanwhile
    if log is not None:
        log(f"lagrangian-zoo: compiling the RK4 kernel once into {path.parent} (1-2 min of CPU; "
            f"LAGRANGIAN_ZOO_KERNEL=off skips it)")
    with tempfile.TemporaryDirectory(dir=path.parent) as tmp:
        out = Path(tmp) / path.name
        try:
            run = subprocess.run(command(out), capture_output=True, text=True, timeout=BUILD_TIMEOUT)
        except subprocess.TimeoutExpired:
            raise ZooError(f"compiling the kernel took more than {BUILD_TIMEOUT} s") from None
        if run.returncode != 0:
            tail = "\n".join(run.stderr.strip().splitlines()[-12:])
            raise ZooError(f"compiling the kernel failed (exit {run.returncode}):\n{tail}")
        os.replace(out, path)      # atomic: other processes see the whole library or none
    # older builds for this pin installation (older sources, compilers); other environments' stay
    for stale in path.parent.glob(f"lz_rk4_{_short_hash(str(pin_prefix()))}_*.so"):
        if stale != path:
            stale.unlink(missing_ok=True)
    return path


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


def library():
    """The loaded kernel library, or None (mode off, or unavailable in auto: the reason is warned once)."""
    m = mode()
    if m == "off":
        return None
    with _lock:
        if "lib" not in _state and "error" not in _state:
            try:
                _state["lib"] = _load(build(log=lambda s: print(s, file=sys.stderr, flush=True)))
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
        out.update(library=str(path), built=path.is_file())
    except ZooError as exc:
        out.update(library=None, built=False, error=str(exc))
    if "error" in _state:
        out["error"] = _state["error"]
    return out


def _ptr(a):
    # the address as an int (ctypes passes it as void *): data_as() costs ~25 us a call, 18 calls per
    # kernel call, which a zero-order-hold segment of two steps felt
    return None if a is None else a.ctypes.data


class Model:
    """A C++ copy of a pin.Model inside the kernel, checked against the Python model's ABA."""

    CHECK_RTOL = 1e-12   # the same compiled ABA on the same numbers: round-off only

    def __init__(self, lib, model):
        self.lib = lib
        self.nq, self.nv = model.nq, model.nv
        n = model.njoints
        kinds = [j.shortname() for j in model.joints]
        bad = sorted({k for k in kinds[1:] if k not in KIND_CODES})
        if bad:
            raise ZooError(f"the kernel does not build joints of kind {', '.join(bad)}")
        parent = np.array(model.parents, dtype=np.int32)
        kind = np.array([0] + [KIND_CODES[k] for k in kinds[1:]], dtype=np.int32)
        axis = np.zeros((n, 3))
        place = np.zeros((n, 12))
        inertia = np.zeros((n, 10))
        for i in range(n):
            if kinds[i] in AXIS_KINDS:
                axis[i] = model.joints[i].extract().axis
            M = model.jointPlacements[i]
            place[i, :9], place[i, 9:] = M.rotation.ravel(), M.translation
            Y = model.inertias[i]
            C = Y.inertia
            inertia[i] = [Y.mass, *Y.lever, C[0, 0], C[0, 1], C[0, 2], C[1, 1], C[1, 2], C[2, 2]]
        gravity = np.array(model.gravity.linear, dtype=float)
        armature = np.array(model.armature, dtype=float)
        from ..simulate import needs_chart_jacobian
        self.chart_jac = needs_chart_jacobian(model)
        err = ctypes.create_string_buffer(512)
        h = lib.lz_new(n, _ptr(parent), _ptr(kind), _ptr(axis), _ptr(place), _ptr(inertia), _ptr(gravity),
                       _ptr(armature), int(self.chart_jac), err, 512)
        if not h:
            raise ZooError(f"the kernel could not build the model: {err.value.decode()}")
        self.handle = ctypes.c_void_p(h)
        sizes = (ctypes.c_int * 3)()
        lib.lz_sizes(self.handle, sizes)
        if tuple(sizes) != (model.nq, model.nv, model.njoints):
            raise ZooError(f"the kernel's model has (nq, nv, njoints) = {tuple(sizes)}, Python's "
                           f"{(model.nq, model.nv, model.njoints)}")
        self._check(model)

    def _check(self, model):
        rng = np.random.default_rng(0)
        data = model.createData()
        checked = 0
        for _ in range(6):
            # a state near neutral (integrate keeps quaternions and (cos, sin) pairs on the manifold)
            q = pin.integrate(model, pin.neutral(model), rng.uniform(-1, 1, model.nv))
            v, tau = rng.normal(size=model.nv), rng.normal(size=model.nv)
            ref = pin.aba(model, data, q, v, tau)
            if not np.all(np.isfinite(ref)):      # a model singular there (a massless chain): no test
                continue
            a = np.empty(model.nv)
            self.lib.lz_aba(self.handle, _ptr(q), _ptr(v), _ptr(tau), _ptr(a))
            if not np.allclose(a, ref, rtol=self.CHECK_RTOL, atol=self.CHECK_RTOL * np.abs(ref).max()):
                raise ZooError(f"the kernel's copy of the model gives ABA {a.tolist()}, Python's {ref.tolist()}")
            checked += 1
            if checked == 3:
                return
        raise ZooError("the model's ABA is not finite at states near neutral; the kernel's copy cannot be checked")

    def __del__(self):
        try:
            self.lib.lz_free(self.handle)
        except Exception:       # interpreter shutdown: the library may be gone already
            pass

    def rk4(self, Q, V, W, tau_in, damping, coulomb, v_eps, hs, rec_idx, threads=1, energy=False,
            max_speed=1e6, out=None, desc=None, par=None, ts=None, pm=None):
        """Advance B rows (Q (B, nq), V (B, nv), W (B, 3), modified in place) by the steps ``hs``,
        inputs held (tau_in (1 or B, nv) [N m or N]); friction -damping v - coulomb tanh(v / v_eps)
        (damping, coulomb: (1 or B, nv), coulomb None for none; v_eps (1 or B,)). Records the state
        after rec_idx[j] steps, into ``out`` = (Qrec, Vrec, Wrec) when given (C-contiguous float64
        arrays of shapes (nrec, B, nq), (nrec, B, nv), (nrec, B, 3): a recorder's own buffers, so
        nothing is copied), else into new arrays. desc: the plant's components (``elements.describe``;
        None: none), par their doubles (1 or B, len) (default desc.par); ts (len(hs),) the steps' start
        times [s] (elements and prescribed motion depend on t); pm the prescribed motion's table
        (``elements.prescribed_table``). Returns (Qrec, Vrec, Wrec, Erec (or None), fail
        (B,): the step a row diverged at, before which it stopped, else -1)."""
        B = Q.shape[0]
        hs = np.ascontiguousarray(hs, dtype=float)
        rec_idx = np.ascontiguousarray(rec_idx, dtype=np.int32)
        nrec = rec_idx.size
        if out is None:
            out = (np.empty((nrec, B, self.nq)), np.empty((nrec, B, self.nv)), np.empty((nrec, B, 3)))
        Qrec, Vrec, Wrec = out
        for a, shape in zip(out, ((nrec, B, self.nq), (nrec, B, self.nv), (nrec, B, 3))):
            if a.shape != shape or not a.flags.c_contiguous or a.dtype != np.float64:
                raise ZooError(f"kernel output of shape {a.shape} must be C-contiguous float64 of shape {shape}")
        Erec = np.empty((nrec, B, 2)) if energy else None
        fail = np.empty(B, dtype=np.int32)
        arrs = [np.ascontiguousarray(a, dtype=float) for a in (tau_in, damping)]
        mu = None if coulomb is None else np.ascontiguousarray(coulomb, dtype=float)
        eps = np.ascontiguousarray(np.atleast_1d(v_eps), dtype=float)
        for a, name in ((Q, "Q"), (V, "V"), (W, "W")):
            if not (a.flags.c_contiguous and a.dtype == np.float64):
                raise ZooError(f"kernel state {name} must be a C-contiguous float64 array")
        ints, par, ts, pm = _components(desc, par, ts, pm, hs.size)
        err = ctypes.create_string_buffer(512)
        rc = self.lib.lz_rk4(self.handle, B, int(threads), _ptr(Q), _ptr(V), _ptr(W), _ptr(arrs[0]), arrs[0].shape[0],
                             _ptr(arrs[1]), arrs[1].shape[0], _ptr(mu), 0 if mu is None else mu.shape[0], _ptr(eps),
                             eps.shape[0], _ptr(ints), 0 if ints is None else ints.size, _ptr(par),
                             0 if par is None else par.shape[0], 0 if par is None else par.shape[1], _ptr(pm),
                             hs.size, _ptr(ts), _ptr(hs), nrec, _ptr(rec_idx), _ptr(Qrec), _ptr(Vrec), _ptr(Wrec),
                             _ptr(Erec), float(max_speed), _ptr(fail), err, 512)
        if rc < 0:
            raise ZooError(f"the kernel refused the plant's description: {err.value.decode()}")
        return Qrec, Vrec, Wrec, Erec, fail


    def rhs(self, Q, V, t, tau_in, damping, coulomb, v_eps, desc=None, par=None, pm=None, energy=False):
        """The right-hand side at B states (Q (B, nq), V (B, nv)) and time t [s]: (A (B, nv) the
        accelerations, P (B, 3) the powers (input, friction, external) [W], E (B, 2) (kinetic,
        potential + stored) [J] or None). Arguments as ``rk4``; pm: the prescribed (q_b, v_b, a_b) at t.
        A row where the right-hand side is undefined (a wheel lying flat) gets NaN accelerations."""
        Q = np.ascontiguousarray(np.atleast_2d(Q), dtype=float)
        V = np.ascontiguousarray(np.atleast_2d(V), dtype=float)
        B = Q.shape[0]
        A, P = np.empty((B, self.nv)), np.empty((B, 3))
        E = np.empty((B, 2)) if energy else None
        tau = np.ascontiguousarray(np.atleast_2d(tau_in), dtype=float)
        b = np.ascontiguousarray(np.atleast_2d(damping), dtype=float)
        mu = None if coulomb is None else np.ascontiguousarray(np.atleast_2d(coulomb), dtype=float)
        eps = np.ascontiguousarray(np.atleast_1d(v_eps), dtype=float)
        if desc is not None and desc.prescribed:
            pm = np.ascontiguousarray(pm, dtype=float)[None]
        ints, par, _, pm = _components(desc, par, None, pm, 1)
        err = ctypes.create_string_buffer(512)
        rc = self.lib.lz_rhs(self.handle, B, _ptr(Q), _ptr(V), float(t), _ptr(tau), tau.shape[0], _ptr(b), b.shape[0],
                             _ptr(mu), 0 if mu is None else mu.shape[0], _ptr(eps), eps.shape[0], _ptr(ints),
                             0 if ints is None else ints.size, _ptr(par), 0 if par is None else par.shape[0],
                             0 if par is None else par.shape[1], _ptr(pm), _ptr(A), _ptr(P), _ptr(E), err, 512)
        if rc < 0:
            raise ZooError(f"the kernel refused the plant's description: {err.value.decode()}")
        return A, P, E


def _components(desc, par, ts, pm, nsteps):
    """The C arrays of a description (or Nones), checked for shape."""
    ts = None if ts is None else np.ascontiguousarray(ts, dtype=float)
    if ts is not None and ts.shape != (nsteps,):
        raise ZooError(f"kernel step times of shape {ts.shape}, expected ({nsteps},)")
    if desc is None:
        return None, None, ts, None
    par = np.ascontiguousarray(np.atleast_2d(desc.par if par is None else par), dtype=float)
    if par.shape[1] == 0:                 # constraints or prescribed motion without doubles: a valid pointer
        par = np.zeros((par.shape[0], 1))
    if desc.prescribed:
        if pm is None or pm.shape[0] != nsteps:
            raise ZooError("prescribed motion needs its table at every step (elements.prescribed_table)")
        pm = np.ascontiguousarray(pm, dtype=float)
    return np.ascontiguousarray(desc.ints, dtype=np.int32), par, ts, pm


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
    from ..batch import dynamic_signature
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
