"""The batch engine's compiled path: fixed-step RK4 of a whole batch in the compiled kernel
(``lagrangian_zoo.kernel``), without Python per step. Inputs are evaluated once per held segment for
the whole batch, then each dynamics group advances its rows in OpenMP threads."""
from __future__ import annotations

import numpy as np

from .. import kernel
from ..errors import ZooError
from ..integrators.timegrid import TIME_EPS, segment_end


def kernel_groups(rhs, plants, u_obj):
    """([(rows or None, kernel model, description, per-row parameters, prescribed plant or None)] per
    dynamics group, None) when the compiled kernel can run this batch (every plant eligible, inputs
    held over each step), else (None, why not: the Python loop runs, and the result says so)."""
    unique = {id(p): p for p in plants}.values()
    for p in unique:
        if kernel.mode() == "off" or not u_obj.hold or kernel.eligible(p) is not None:
            return None, kernel.why_not(p, u_obj.hold)
    out = []
    for g in rhs.groups:
        km = kernel.for_plant(g.plants[0])
        if km is None:
            return None, kernel.why_not(g.plants[0])
        descs = [kernel.describe(p) for p in g.plants]
        if any(not np.array_equal(d.ints, descs[0].ints) for d in descs):
            return None, "rows with different force elements or constraints in one dynamics group"
        pm = None
        if descs[0].prescribed:
            fns = {id(p.prescribed.motion_fn) for p in g.plants}
            if len(fns) > 1:
                return None, "rows with different prescribed motions"
            pm = g.plants[0]
        out.append((None if rhs.single_group else g.rows, km, descs[0], np.array([d.par for d in descs]), pm))
    return out, None


def _record_steps(steps, times):
    """Boolean mask over step starts: which ones the recorder keeps (its times, in order)."""
    idx = np.clip(np.searchsorted(steps, times - TIME_EPS), 0, len(steps) - 1)
    if np.any(np.abs(steps[idx] - times) > TIME_EPS):
        raise ZooError("internal: a recording time is not a step time")
    mask = np.zeros(len(steps), dtype=bool)
    mask[idx] = True
    return mask


def rk4_kernel(compiled, rhs, steps, segment, rec, state, u_of, progress, energy):
    """The RK4 branch of ``_integrate`` in the compiled kernel: per held input segment, inputs are
    evaluated once for the batch (as the Python loop does), then each dynamics group runs its rows'
    steps in C++ (OpenMP over rows, ``threads``), in chunks of at most ``kernel.CHUNK`` traj-steps."""
    n, B = len(steps), rhs.B
    keep = _record_steps(steps, rec.times)
    chunk = max(1, kernel.CHUNK // B)
    k = 0
    while k < n - 1:
        seg_end = segment_end(segment, k)
        U = state["U"] = u_of(steps[k], state["Q"], state["V"])
        tau = np.ascontiguousarray(rhs._tau_in(U), dtype=float)
        while k < seg_end:
            k1 = min(seg_end, k + chunk)
            hs = np.diff(steps[k:k1 + 1])
            rel = np.flatnonzero(keep[k:k1])
            j0, m = rec.j, rel.size
            ts = steps[k:k1]
            for rows, km, desc, par, pm_plant in compiled:
                sel = slice(None) if rows is None else rows
                pm = None if pm_plant is None else kernel.prescribed_table(pm_plant, ts, hs)
                Q = np.ascontiguousarray(state["Q"][sel], dtype=float)
                V = np.ascontiguousarray(state["V"][sel], dtype=float)
                W = np.ascontiguousarray(state["W"][sel], dtype=float)
                n_rows = len(Q)
                # one group: the kernel writes into the recorder's buffers (no copy of the samples)
                direct = (rec.q[j0:j0 + m], rec.v[j0:j0 + m], rec.work[j0:j0 + m]) if rows is None else None
                Qr, Vr, Wr, Er, fail = km.rk4(
                    Q, V, W, tau[sel], rhs.damping[sel], None if rhs.coulomb is None else rhs.coulomb[sel],
                    rhs.v_eps[sel, 0], hs, rel, threads=min(rhs.threads, n_rows), energy=energy, max_speed=np.inf,
                    out=direct, desc=desc, par=par, ts=ts, pm=pm)
                if np.any(fail >= 0):
                    i = int(np.argmax(fail >= 0))
                    bad = i if rows is None else int(rows[i])
                    raise ZooError(f"simulation of trajectory {bad} diverged at t = {steps[k + fail[i]]:.6g} s "
                                   f"(non-finite state); reduce dt")
                state["Q"][sel], state["V"][sel], state["W"][sel] = Q, V, W
                if direct is None:
                    rec.q[j0:j0 + m, sel], rec.v[j0:j0 + m, sel], rec.work[j0:j0 + m, sel] = Qr, Vr, Wr
                if energy:
                    rec.energy[j0:j0 + m, sel] = Er.sum(axis=2)
            rec.u[j0:j0 + m] = U
            rec.j += m
            k = k1
            if progress is not None:
                progress(k / (n - 1))
    if keep[n - 1]:
        rec.push(state["Q"], state["V"], state["U"], state["W"])
