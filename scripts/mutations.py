"""Mutation testing of the physics: deliberate bugs the fast suite must catch.

Each mutation is a named physics bug (a flipped sign, a lost factor, a dropped term) written as
(file, exact source snippet, replacement) plus the fast tests that are expected to catch it. For
each one the script copies the source tree once into a temporary folder, applies the mutation
there (the working tree is never touched), runs the mutation's tests (``-m "not slow"``; with
``--full`` the whole fast suite) and restores the file, then prints a kill table:

    mutation  |  result  |  killed by  |  time

KILLED: a test failed (the first failing test is named). SURVIVED: every test passed, i.e. a
missing test: write one. STALE: the snippet is no longer found exactly once in the source (the
code moved on; update the snippet), which fails the run as a survivor does, so the list stays
honest. The exit status is 0 only if every mutation was killed.

Usage:
    python scripts/mutations.py                 # every mutation, its own test selection
    python scripts/mutations.py --list          # names and what each one breaks
    python scripts/mutations.py NAME [NAME...]  # only these
    python scripts/mutations.py --full          # the whole fast suite for each (slow: ~the suite x N)

Cost: one pytest run per mutation (3-11 s on 2 idle cores, the whole list 4 min); a mutation of the compiled kernel's
source rebuilds the kernel (~1.5 min CPU) in a temporary cache of its own, so that the developer's
cache (LAGRANGIAN_ZOO_CACHE) keeps its build for the others.
"""
from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from lagrangian_zoo.atomic import write_text  # the copy's files too: an interrupt leaves no half-written source

ROOT = Path(__file__).resolve().parents[1]
KERNEL_SOURCE = "lagrangian_zoo/kernel/rk4_kernel.cpp"


@dataclass(frozen=True)
class Mutation:
    name: str
    what: str          # the bug, in words
    file: str          # relative to the repository root
    snippet: str       # exact text, found exactly once in the file
    replacement: str
    tests: tuple       # pytest node ids or files (fast tests) expected to kill it


M = Mutation
MUTATIONS = [
    # ---- force elements (lagrangian_zoo/forces/) -------------------------------------------------
    M("spring_damper_damping_sign", "SpringDamper: damper force along the wrong direction (pumps energy)",
      "lagrangian_zoo/forces/springs.py",
      "tension = spring + self.c * float(u @ (J @ v))", "tension = spring - self.c * float(u @ (J @ v))",
      ("tests/test_force_elements.py",)),
    M("joint_spring_damper_dropped", "JointSpring: the damper term -c theta' dropped",
      "lagrangian_zoo/forces/springs.py",
      "total[self._iv] = spring - self.c * v[self._iv]", "total[self._iv] = spring",
      ("tests/test_force_elements.py",)),
    M("joint_spring_stiffness_sign", "JointSpring: spring pushes away from theta0",
      "lagrangian_zoo/forces/springs.py",
      "spring = -self.k * self._deflection(q)", "spring = self.k * self._deflection(q)",
      ("tests/test_force_elements.py",)),
    M("end_stop_lower_damping_dropped", "EndStop: no damping at the lower stop",
      "lagrangian_zoo/forces/joints.py",
      "total[self._iv] = max(self.k * d - self.c * v[self._iv], 0.0)", "total[self._iv] = max(self.k * d, 0.0)",
      ("tests/test_end_stop.py",)),
    M("end_stop_upper_damping_dropped", "EndStop: no damping at the upper stop",
      "lagrangian_zoo/forces/joints.py",
      "total[self._iv] = -max(-self.k * d + self.c * v[self._iv], 0.0)", "total[self._iv] = -max(-self.k * d, 0.0)",
      ("tests/test_end_stop.py",)),
    M("bushing_damper_dropped", "Bushing: the translational damper C Delta' dropped",
      "lagrangian_zoo/forces/springs.py",
      'damper = -Jt.T @ (self._C * kin["ddelta"])', 'damper = -0.0 * Jt.T @ (self._C * kin["ddelta"])',
      ("tests/test_force_elements.py", "tests/test_zoo_conformance.py::test_scenarios[rail_vehicle]")),
    M("bushing_moment_arm_dropped", "Bushing: the force on a's material point at p_b taken at a's origin",
      "lagrangian_zoo/forces/springs.py",
      "Jrel = Jb[:3] - (Ja[:3] - _skew(d) @ Ja[3:])", "Jrel = Jb[:3] - Ja[:3]",
      ("tests/test_force_elements.py",)),
    M("ground_contact_friction_flipped", "GroundContact: friction along the slip instead of against it",
      "lagrangian_zoo/forces/external.py",
      "ft = -self.mu * fn * vt / np.sqrt(vt @ vt + self.v_eps ** 2)",
      "ft = self.mu * fn * vt / np.sqrt(vt @ vt + self.v_eps ** 2)",
      ("tests/test_ground_contact.py",)),
    M("ground_contact_damping_sign", "GroundContact: normal damper sign flipped (pushes while approaching less)",
      "lagrangian_zoo/forces/external.py",
      "fn = max(0.0, self.k * depth - self.c * min(1.0, depth / self.d_c) * vel[2])",
      "fn = max(0.0, self.k * depth + self.c * min(1.0, depth / self.d_c) * vel[2])",
      ("tests/test_ground_contact.py",)),
    # ---- constraints (lagrangian_zoo/constraints.py) --------------------------------------------
    M("rolling_drift_gyroscopic_dropped", "RollingWheel drift: the w' x r term dropped",
      "lagrangian_zoo/constraints.py",
      "return self.T @ (pddot + _cross(wdot, r) + _cross(w, rdot))", "return self.T @ (pddot + _cross(w, rdot))",
      ("tests/test_rolling.py",)),
    M("rolling_drift_rim_sliding_dropped", "RollingWheel drift: the contact point's motion over the rim (w x r')",
      "lagrangian_zoo/constraints.py",
      "return self.T @ (pddot + _cross(wdot, r) + _cross(w, rdot))", "return self.T @ (pddot + _cross(wdot, r))",
      ("tests/test_rolling.py",)),
    M("rolling_contact_point_sign", "RollingWheel: contact point on the rim's top instead of its bottom",
      "lagrangian_zoo/constraints.py",
      "return M.rotation, a, u, nw, -self.radius * u", "return M.rotation, a, u, nw, self.radius * u",
      ("tests/test_rolling.py",)),
    M("kkt_multiplier_sign", "range-space KKT: the drift enters with the wrong sign",
      "lagrangian_zoo/constraints.py",
      "lam = scipy.linalg.cho_solve(cS, -drift - A @ Minv_rhs, check_finite=False)",
      "lam = scipy.linalg.cho_solve(cS, drift - A @ Minv_rhs, check_finite=False)",
      ("tests/test_rolling.py",)),
    # ---- the plant (lagrangian_zoo/plant.py) ----------------------------------------------------
    M("plant_element_power_counts_stored", "Plant: the springs' stored power counted as dissipated too",
      "lagrangian_zoo/plant.py",
      "power += float((f - f_cons) @ v)", "power += float(f @ v)",
      ("tests/test_force_elements.py",)),
    M("plant_drive_power_dropped", "Plant: the prescribed drive's work left out of work_external",
      "lagrangian_zoo/plant.py",
      "return a, float(tau_in @ v), float(tau_fr @ v), p_ext + float(f_b @ v[b])",
      "return a, float(tau_in @ v), float(tau_fr @ v), p_ext",
      ("tests/test_prescribed_motion.py",)),
    # ---- integrators: the Python core's RK4 step and DOP853 norm (integrators/), the kernel's RK4 ----
    M("rk4_step_weights", "the shared RK4 step (simulate and batch): stage weights 2, 1 -> 1.99, 1.01",
      "lagrangian_zoo/integrators/rk4.py",
      "return Y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)", "return Y + h / 6 * (k1 + 2 * k2 + 1.99 * k3 + 1.01 * k4)",
      ("tests/test_batch.py::test_vectorised_joint_springs_and_constraints",)),
    M("rk4_step_second_stage", "the shared RK4 step: second stage at Y + h/3 k1 instead of h/2",
      "lagrangian_zoo/integrators/rk4.py",
      "k2 = rate(t + h / 2, Y + h / 2 * k1)", "k2 = rate(t + h / 2, Y + h / 3 * k1)",
      ("tests/test_batch.py::test_vectorised_joint_springs_and_constraints",)),
    M("rk4_step_third_stage", "the shared RK4 step: third stage from k1 instead of k2",
      "lagrangian_zoo/integrators/rk4.py",
      "k3 = rate(t + h / 2, Y + h / 2 * k2)", "k3 = rate(t + h / 2, Y + h / 2 * k1)",
      ("tests/test_batch.py",)),
    M("dop853_batched_norm_easiest_row", "the batch DOP853 accepts a step when the easiest row passes (min norm)",
      "lagrangian_zoo/integrators/dop853.py",
      "return float(norms.max())", "return float(norms.min())",
      ("tests/test_batch.py",)),
    M("held_segment_input_dropped", "a zero-order-hold segment in the kernel runs with zero input torque",
      "lagrangian_zoo/simulate/rk4.py",
      "held.tau[0] = plant.B @ u_held", "held.tau[0] = 0.0 * (plant.B @ u_held)",
      ("tests/test_controller_rate.py",)),
    M("kernel_rk4_weights", "the compiled kernel's RK4: stage weights 2, 1 -> 1.99, 1.01",
      KERNEL_SOURCE,
      "vv = v + hh / 6 * (vk[0] + 2 * vk[1] + 2 * vk[2] + vk[3]);",
      "vv = v + hh / 6 * (vk[0] + 2 * vk[1] + 1.99 * vk[2] + 1.01 * vk[3]);",
      ("tests/test_batch.py::test_batched_controller_equals_per_row_law",)),
    # ---- the compiled kernel's element and constraint functions (each costs a kernel rebuild) -------
    M("kernel_spring_damper_damping_sign", "kernel SpringDamper: damper force along the wrong direction",
      KERNEL_SOURCE,
      "const double damper = c * u.dot(J * v);", "const double damper = -c * u.dot(J * v);",
      ("tests/test_kernel_elements.py",)),
    M("kernel_end_stop_lower_damping_dropped", "kernel EndStop: no damping at the lower stop",
      KERNEL_SOURCE,
      "tot = std::max(k * pen - c * v[iv], 0.0);", "tot = std::max(k * pen, 0.0);",
      ("tests/test_kernel_elements.py",)),
    M("kernel_ground_contact_friction_flipped", "kernel GroundContact: friction along the slip",
      KERNEL_SOURCE,
      "const double scale = -mu * fn / std::sqrt(", "const double scale = mu * fn / std::sqrt(",
      ("tests/test_kernel_elements.py",)),
    M("kernel_rolling_drift_gyroscopic_dropped", "kernel RollingWheel drift: the w' x r term dropped",
      KERNEL_SOURCE,
      "out = T * (pddot + wdot.cross(r) + w.cross(rdot));", "out = T * (pddot + w.cross(rdot));",
      ("tests/test_kernel_elements.py",)),
    M("kernel_kkt_multiplier_sign", "kernel range-space KKT: the drift enters with the wrong sign",
      KERNEL_SOURCE,
      "Vec lam = cS.solve(-drift - A * Minv_rhs);", "Vec lam = cS.solve(drift - A * Minv_rhs);",
      ("tests/test_rolling.py::test_disc_rolls_kkt_equals_null_space_energy_conserved",)),
    M("kernel_drive_power_dropped", "kernel: the prescribed drive's work left out of work_external",
      KERNEL_SOURCE,
      "pw[2] += fb * ve[bj];", "pw[2] += 0.0 * fb * ve[bj];",
      ("tests/test_prescribed_motion.py::test_prescribed_run_follows_the_drive_and_balances_energy",)),
    # ---- coordinate maps (lagrangian_zoo/coordinates.py) -----------------------------------------
    M("planar_velocity_map_transposed", "planar base: world -> body velocity rotated the wrong way",
      "lagrangian_zoo/coordinates.py",
      "v[s.idx_v:s.idx_v + 3] = [c * pd[0] + sn * pd[1], -sn * pd[0] + c * pd[1], pd[2]]",
      "v[s.idx_v:s.idx_v + 3] = [c * pd[0] - sn * pd[1], sn * pd[0] + c * pd[1], pd[2]]",
      ("tests/test_rolling.py", "tests/test_coordinates.py")),
    M("continuous_joint_angle_swapped", "continuous joint: (cos, sin) stored as (sin, cos)",
      "lagrangian_zoo/coordinates.py",
      "q[iq], q[iq + 1] = np.cos(theta[k]), np.sin(theta[k])",
      "q[iq], q[iq + 1] = np.sin(theta[k]), np.cos(theta[k])",
      ("tests/test_coordinates.py",)),
    # ---- the cross-check's classifier ------------------------------------------------------------
    M("classifier_tolerance_widened", "cross-check: 'agrees' tolerance widened 1000x (1e-9 -> 1e-6)",
      "lagrangian_zoo/crosscheck/classify.py",
      "TOLERANCE = 1e-9", "TOLERANCE = 1e-6",
      ("tests/test_crosscheck_core.py",)),
]


def _copy_tree(dest: Path):
    """The working tree as it is (tracked and untracked, not ignored files) into dest."""
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=ROOT, check=True,
                           capture_output=True).stdout.decode().split("\0")
    for rel in filter(None, files):
        src = ROOT / rel
        if src.is_file():
            (dest / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / rel)


def _first_failure(output: str) -> str:
    m = re.search(r"^(?:FAILED|ERROR) (\S+)", output, re.M)
    return m.group(1) if m else ""


def run_one(mut: Mutation, tree: Path, full: bool, kernel_cache: Path, timeout: float) -> dict:
    path = tree / mut.file
    original = path.read_text()
    if original.count(mut.snippet) != 1:
        return {"result": "STALE", "by": f"snippet found {original.count(mut.snippet)} times in {mut.file}",
                "time": 0.0}
    write_text(path, original.replace(mut.snippet, mut.replacement))
    env = dict(os.environ, PYTHONPATH=str(tree), PYTHONDONTWRITEBYTECODE="1")
    if mut.file == KERNEL_SOURCE:
        env["LAGRANGIAN_ZOO_CACHE"] = str(kernel_cache)
    selection = ["tests"] if full else list(mut.tests)
    # -n 0: one process. Under pyproject's "-n auto" (pytest-xdist) a -x stop after a failure exits 2
    # ("interrupted"), which read as ERROR, not KILLED, for every mutation; one process also makes the
    # first failure the first in file order.
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-n", "0", "-m", "not slow", "-p", "no:cacheprovider",
           *selection]
    start = time.monotonic()
    try:
        proc = subprocess.run(cmd, cwd=tree, env=env, capture_output=True, text=True, timeout=timeout)
        out, code = proc.stdout + proc.stderr, proc.returncode
    except subprocess.TimeoutExpired:
        out, code = "", None
    finally:
        write_text(path, original)
    elapsed = time.monotonic() - start
    if code is None:
        return {"result": "TIMEOUT", "by": f"no verdict in {timeout:g} s", "time": elapsed}
    if code == 0:
        return {"result": "SURVIVED", "by": "", "time": elapsed}
    if code == 1:
        return {"result": "KILLED", "by": _first_failure(out), "time": elapsed}
    # 2..5: interrupted, internal or usage error, nothing collected: no verdict about the physics
    return {"result": "ERROR", "by": f"pytest exit {code}: {out.strip().splitlines()[-1] if out.strip() else ''}",
            "time": elapsed}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("names", nargs="*", help="mutations to run (default: all)")
    ap.add_argument("--list", action="store_true", help="list the mutations and exit")
    ap.add_argument("--full", action="store_true", help="run the whole fast suite for each mutation")
    ap.add_argument("--timeout", type=float, default=900.0, help="seconds per mutation (default 900)")
    args = ap.parse_args(argv)
    by_name = {m.name: m for m in MUTATIONS}
    unknown = [n for n in args.names if n not in by_name]
    if unknown:
        ap.error(f"unknown mutation(s) {unknown}; see --list")
    chosen = [by_name[n] for n in args.names] or MUTATIONS
    if args.list:
        for m in chosen:
            print(f"{m.name:36s} {m.file:40s} {m.what}")
        return 0
    rows = []
    with tempfile.TemporaryDirectory(prefix="lz-mutations-") as tmp:
        tree, kernel_cache = Path(tmp) / "tree", Path(tmp) / "kernel-cache"
        _copy_tree(tree)
        for m in chosen:
            r = run_one(m, tree, args.full, kernel_cache, args.timeout)
            rows.append((m.name, r))
            print(f"{m.name:36s} {r['result']:8s} {r['time']:6.1f} s  {r['by']}", flush=True)
    print("\n| mutation | result | killed by | time [s] |\n|---|---|---|---|")
    for name, r in rows:
        print(f"| {name} | {r['result']} | {r['by']} | {r['time']:.0f} |")
    bad = [name for name, r in rows if r["result"] != "KILLED"]
    print(f"\n{len(rows) - len(bad)} of {len(rows)} killed" + (f"; not killed: {', '.join(bad)}" if bad else ""))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
