"""The kernel's C++ copy of a pin.Model (checked against the Python model's ABA before use) and its
two entry points: ``rk4`` (the fixed-step loop of B rows) and ``rhs`` (the right-hand side at B states)."""
from __future__ import annotations

import ctypes

import numpy as np
import pinocchio as pin

from ..errors import ZooError
from ..joints import needs_chart_jacobian

# pinocchio's joint kinds (JointModel.shortname()) -> the kernel's codes (enum Kind in rk4_kernel.cpp)
KIND_CODES = {name: i for i, name in enumerate((
    "JointModelRX", "JointModelRY", "JointModelRZ", "JointModelRevoluteUnaligned",
    "JointModelRUBX", "JointModelRUBY", "JointModelRUBZ", "JointModelRevoluteUnboundedUnaligned",
    "JointModelPX", "JointModelPY", "JointModelPZ", "JointModelPrismaticUnaligned",
    "JointModelFreeFlyer", "JointModelPlanar", "JointModelSpherical", "JointModelSphericalZYX",
    "JointModelTranslation"))}
AXIS_KINDS = {"JointModelRevoluteUnaligned", "JointModelRevoluteUnboundedUnaligned", "JointModelPrismaticUnaligned"}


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


class HeldSegments:
    """One trajectory stepped by the kernel over held-input segments of a fixed step grid, with the
    call's arguments prepared once per run: per segment only the input torque, the step range and
    the record's rows change. A zero-order-hold controller calls ``run`` once per sample, a few
    steps each, so what a call costs in Python is the controller rate's overhead (``bench.controller_rate``).

    steps: the step ends [s] (len n + 1); the state (q, v, W) lives in ``Q``, ``V``, ``W`` (1, ...);
    samples go straight into a ``recording.Record``'s buffers."""

    def __init__(self, km: Model, steps, damping, coulomb, v_eps, desc, max_speed):
        self.km, self.lib, self.max_speed = km, km.lib, float(max_speed)
        self.Q, self.V, self.W = np.zeros((1, km.nq)), np.zeros((1, km.nv)), np.zeros((1, 3))
        self.tau = np.zeros((1, km.nv))
        self.damping = np.ascontiguousarray(np.atleast_2d(damping), dtype=float)
        self.mu = None if coulomb is None else np.ascontiguousarray(np.atleast_2d(coulomb), dtype=float)
        self.eps = np.ascontiguousarray(np.atleast_1d(v_eps), dtype=float)
        self.ts = np.ascontiguousarray(steps[:-1], dtype=float)
        self.hs = np.ascontiguousarray(np.diff(steps), dtype=float)
        self.ints = self.par = None
        if desc is not None:
            self.ints = np.ascontiguousarray(desc.ints, dtype=np.int32)
            self.par = np.ascontiguousarray(np.atleast_2d(desc.par), dtype=float)
            if self.par.shape[1] == 0:      # a valid pointer (see _components)
                self.par = np.zeros((1, 1))
        self.fail = np.empty(1, dtype=np.int32)
        self.err = ctypes.create_string_buffer(512)
        self.rel = np.empty(0, dtype=np.int32)
        # the addresses, taken once: ``ndarray.ctypes`` costs ~1.5 us a call, ~15 per call of lz_rk4
        mu, ints, par = self.mu, self.ints, self.par
        self._head = (km.handle, 1, 1, _ptr(self.Q), _ptr(self.V), _ptr(self.W), _ptr(self.tau), 1,
                      _ptr(self.damping), 1, _ptr(mu), 0 if mu is None else 1, _ptr(self.eps), 1, _ptr(ints),
                      0 if ints is None else ints.size, _ptr(par), 0 if par is None else 1,
                      0 if par is None else par.shape[1])
        self._ts, self._hs, self._fail = _ptr(self.ts), _ptr(self.hs), _ptr(self.fail)
        self.every = np.arange(0, dtype=np.int32)
        self._record, self._rel, self._every = (None, None), _ptr(self.rel), _ptr(self.every)

    def _relative(self, idx, k):
        """idx - k as the int32 record indices of a call, in a buffer of this stepper (reused)."""
        if self.rel.size < idx.size:
            self.rel = np.empty(max(idx.size, 2 * self.rel.size), dtype=np.int32)
            self._rel = _ptr(self.rel)
        rel = self.rel[:idx.size]
        np.subtract(idx, k, out=rel)
        return rel

    def _record_ptrs(self, record):
        """The base addresses of a Record's q, v, work and parts buffers (again when they grew)."""
        if self._record[0] is not record.data:
            d = record.data
            self._record = (d, (_ptr(d["q"]), _ptr(d["v"]), _ptr(d["work"]), _ptr(d["parts"])))
        return self._record[1]

    def run(self, k, k1, idx, record, pm=None):
        """Steps k .. k1 - 1 from the state in Q, V, W (updated in place), recording the state before
        each step idx[j] (ascending, in [k, k1)) into ``record`` from its reserved row on
        (``Record.reserve``; the energies into its parts). pm: the prescribed motion's table of these
        steps, or None. Returns (the step, relative to k, the row diverged at, before which it
        stopped, else -1; the record indices idx - k)."""
        rel = self._relative(idx, k)
        return self._call(k, k1, rel.size, self._rel, record, pm), rel

    def run_steps(self, k, k1, record, pm=None) -> int:
        """``run`` recording the state before every step k .. k1 - 1 (a grid without off-grid
        breakpoints: no index array to build). Returns the step a row diverged at, else -1."""
        if self.every.size < k1 - k:
            self.every = np.arange(max(k1 - k, 2 * self.every.size), dtype=np.int32)
            self._every = _ptr(self.every)
        return self._call(k, k1, k1 - k, self._every, record, pm)

    def _call(self, k, k1, nrec, rel_ptr, record, pm):
        nq, nv = self.km.nq, self.km.nv
        i = record.reserve(nrec)
        q, v, w, e = self._record_ptrs(record)
        rc = self.lib.lz_rk4(*self._head, _ptr(pm), k1 - k, self._ts + 8 * k, self._hs + 8 * k, nrec, rel_ptr,
                             q + 8 * nq * i, v + 8 * nv * i, w + 24 * i, e + 16 * i, self.max_speed, self._fail,
                             self.err, 512)
        if rc < 0:
            raise ZooError(f"the kernel refused the plant's description: {self.err.value.decode()}")
        return int(self.fail[0])
