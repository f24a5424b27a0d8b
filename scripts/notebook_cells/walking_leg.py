"""The walking leg's notebook: its cells (scripts/make_notebooks.py writes notebooks/walking_leg.ipynb)."""
from nbformat.v4 import new_code_cell, new_markdown_cell

from ._common import SETUP

CELLS = [
    new_markdown_cell("""# Four-link walking leg on a moving body

A vehicle body on a free-flyer base with a bottom-mounted leg: shoulder q1, hip q2, knee q3 and a sprung
foot q4, from *Derivation of Equations of Motion for a Four Link Robotic Leg for a Walking Vehicle*
(J. Arkansas Acad. Sci. 53, 1999), with masses and inertias of the Solo-12 leg. Model card:
`robots/walking_leg/README.md` (axes: the paper's equations put E3 down, along gravity).

This notebook: the free-floating leg conserving momentum, the paper's inverse kinematics, its
Newton-Euler equations against Pinocchio, a stance with ground contact, a swing under body motion,
and the term-by-term check of the paper's printed kinematics and dynamics."""),
    new_code_cell(SETUP),
    new_code_cell('''from lagrangian_zoo.mechanisms.walking_leg import kinematics as WK, newton_euler as WNE
from lagrangian_zoo.mechanisms.walking_leg import references as WR

mech = lz.load("walking_leg")
print(mech.model.nq, mech.model.nv, mech.joint_names)
print(mech.coordinates.names)'''),
    new_markdown_cell("## Free-floating in zero gravity (`passive`)\nLinear and angular momentum about the "
                      "centre of mass stay constant while the body tumbles and the joints swing."),
    new_code_cell('''import pinocchio as pin

tr = lz.run_scenario(mech, "passive", integrator="adaptive", t_final=1.0, dt=1e-3)
m0 = lz.load("walking_leg", g=0.0)
H = np.array([pin.computeCentroidalMomentum(m0.model, m0.data, q, v).vector.copy() for q, v in zip(tr.q, tr.v)])
drift = np.abs(H - H[0]).max(axis=0)
print("linear momentum drift / |h|:", drift[:3].max() / np.linalg.norm(H[0, :3]))
print("angular momentum drift / |h|:", drift[3:].max() / np.linalg.norm(H[0, 3:]))
print("energy drift / E:", np.abs(tr.energy - tr.energy[0]).max() / tr.energy[0])
fig, ax = plt.subplots(figsize=(8, 3))
for k in range(6, 10):
    ax.plot(tr.t, tr.p[:, k], label=tr.coordinate_names[k])
ax.set_xlabel("t [s]")
ax.set_ylabel("joint angle [rad]")
ax.legend()
ax.grid(True)'''),
    new_markdown_cell("## Inverse kinematics (eq. 43)\nEvery branch (shoulder, knee and foot signs) of the "
                      "closed form, checked by Pinocchio's forward kinematics; the same from the command line: "
                      "`lagrangian-zoo ik walking_leg --target 0.05,0.2,0.25 --foot-angle 0.9`."),
    new_code_cell('''target, n = [0.05, 0.2, 0.25], 0.9
for br in WK.BRANCHES:
    q = WK.ik_closed_form(mech.params, target, n, br)
    X, nn, _ = WK.leg_kinematics(mech, q)
    print(f"{str(br):28s} q = {np.round(q, 4)}  FK error {np.linalg.norm(X - target):.1e} m")
try:
    WK.ik_closed_form(mech.params, [0.0, 0.0, 0.6], 1.0)
except WK.IKError as exc:
    print("refused:", exc)'''),
    new_markdown_cell("## The paper's Newton-Euler equations (eqs. 5-8) against Pinocchio's RNEA\nRandom "
                      "states, base motions (positions, Euler angles and their derivatives) and ground forces."),
    new_code_cell('''rng = np.random.default_rng(0)
worst = 0.0
for _ in range(50):
    p, pd, pdd = rng.uniform(-1, 1, 10), rng.uniform(-3, 3, 10), rng.uniform(-20, 20, 10)
    F = rng.uniform(-30, 30, 3)
    diff = WNE.newton_euler(mech.params, p, pd, pdd, F) - WR.pinocchio_torques(mech, p, pd, pdd, F)
    worst = max(worst, np.abs(diff).max())
print(f"max |tau_paper - tau_rnea| = {worst:.1e} N m")'''),
    new_markdown_cell("""## Stance: the body plants the foot and the leg carries load
The body's motion is prescribed (it descends 3 cm and stops); the leg, by PD with gravity compensation
plus a feedforward -J^T F_des, presses on a compliant ground (spring-damper, friction cone) through the
sprung foot. F_des = the leg's weight + a quarter of the body's (Solo stands on four legs)."""),
    new_code_cell('''sc = mech.spec.scenario("stance", mech, t_final=0.7)
st = lz.run_scenario(mech, sc)
contact = sc.elements[0].bind(mech.model)
data = mech.model.createData()
F = []
for q, v in zip(st.q, st.v):
    pin.computeJointJacobians(mech.model, data, q)
    pin.updateFramePlacements(mech.model, data)
    F.append(contact.force(mech.model, data, v))
F = np.array(F)
fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
a1.plot(st.t, F[:, 2], label="ground force, normal")
a1.plot(st.t, np.hypot(F[:, 0], F[:, 1]), label="ground force, tangential")
a1.axhline(sc.extras["supported_force"], ls=":", c="k", label="supported weight")
a1.set_ylabel("[N]")
a1.legend()
a2.plot(st.t, st.p[:, 9] - mech.params["q40"], label="foot spring deflection q4 - q40")
a2.axhline(sc.extras["q_loaded"][3] - mech.params["q40"], ls=":", c="k", label="static prediction")
a2.set_ylabel("[rad]")
a2.set_xlabel("t [s]")
a2.legend()
fig.savefig(OUT / "stance.png", dpi=80)
print(f"final normal force {F[-1, 2]:.4f} N vs supported {sc.extras['supported_force']:.4f} N")
print(f"energy balance {st.energy_balance_error():.1e} J")'''),
    new_markdown_cell("## Swing under body motion\nThe body accelerates forward at 1 m/s² and yaws and rolls; "
                      "the leg tracks the IK of a swing path by joint-space PD with gravity compensation "
                      "(`lagrangian_zoo.control.JointPD`, joints addressed as shoulder, hip, knee)."),
    new_code_cell('''from lagrangian_zoo.replay import write_replay

sw_sc = mech.spec.scenario("swing", mech)
sw = lz.run_scenario(mech, sw_sc)
ref, target = sw_sc.extras["reference"], sw_sc.extras["target"]
foot = np.array([WK.foot_position(mech.params, p[6:10]) for p in sw.p])
path = np.array([target(t) for t in sw.t])
fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(path[:, 1], -path[:, 2], "k:", label="IK swing path")
ax.plot(foot[:, 1], -foot[:, 2], label="foot (simulated)")
ax.set_xlabel("X_d2 [m] (right)")
ax.set_ylabel("-X_d3 [m] (up)")
ax.legend()
ax.axis("equal")
print("max foot error [m]:", np.linalg.norm(foot - path, axis=1).max())
write_replay(sw, OUT / "swing.html")'''),
    new_markdown_cell("## The paper's printed terms against Pinocchio\nKinematics (eqs. 9, 11-17) and "
                      "dynamics (eq. 6's ground force, H, B, A, G of eqs. 21-24): agrees / paper typo / "
                      "unreadable (reconstructed from the paper's own definitions), in the chosen readings: eq. "
                      "22's products in joint rates, eq. 23's ground force on the foot's axes; the other readings "
                      "are checked too, each in full."),
    new_code_cell('''from collections import Counter

from lagrangian_zoo import crosscheck

report = crosscheck.run_check(mech, n_states=12, seed=0)   # the same table: lagrangian-zoo check walking_leg
print(Counter(t.status for t in report.terms))
for t in report.terms:
    if t.status != "agrees":
        print(f"{t.term:8s} {t.status:12s} {t.equation}")
for r in crosscheck.reading_counts(mech, n_states=12, seed=0):   # the chosen reading first
    print(("chosen: " if r.chosen else "other:  ") + r.name, r.counts)'''),
    new_markdown_cell("## Eqs. 25-39 (base motion) term by term\n`base_motion_terms` evaluates the printed "
                      "vectors; eq. 34 (Q4) has I3 where I4 belongs, and every d_i contains Q4."),
    new_code_cell('''rng = np.random.default_rng(1)
p, pd, pdd = rng.uniform(-1, 1, 10), rng.uniform(-2, 2, 10), rng.uniform(-5, 5, 10)
printed = WNE.base_motion_terms(mech.params, p, pd, pdd)
fixed = WNE.base_motion_terms(mech.params, p, pd, pdd, q4_as_printed=False)
for k in ("Q4", "d1_axis", "d4_axis"):
    print(k, "as printed", np.round(printed[k], 6), " with I4:", np.round(fixed[k], 6))'''),
]
