"""The twip_extender notebook: its cells (scripts/make_notebooks.py writes notebooks/twip_extender.ipynb)."""
from nbformat.v4 import new_code_cell, new_markdown_cell

from ._common import SETUP

CELLS = [
    new_markdown_cell("""# Two-wheeled inverted pendulum with a two-link body and a prismatic extender

K. M. Goher and M. O. Tokhi, *A New Configuration of Two-Wheeled Inverted Pendulum: A Lagrangian-Based
Mathematical Approach*: two wheels, link 1 on the axle, a motor driving link 2, a linear actuator
lifting the upper part of link 2 and a payload (5 DOF: deltaL, deltaR, theta1, theta2, Q). Model card:
`robots/twip_extender/README.md`.

This notebook builds the model, simulates `lift_and_hold` (PID and LQR), shows the paper's constants and
errata, the damping study, and writes an offline replay page."""),
    new_code_cell(SETUP),
    new_markdown_cell("## Build\nEvery Table I symbol is a parameter (SI units); the model is validated on load. "
                      "The paper's absolute angles map to the URDF's relative joints with a constant Jacobian J "
                      "(rolling without slipping included): M in paper coordinates is J^T M J."),
    new_code_cell('''from lagrangian_zoo.mechanisms.twip_extender import derivation, paper, paper_terms, studies
from lagrangian_zoo import dynamics

mech = lz.load("twip_extender")
(OUT / "twip_extender.urdf").write_text(mech.urdf)
print(mech.model.nq, mech.model.nv, mech.joint_names)
J = mech.coordinates.jacobian(mech.model)
p = [0, 0, 0.1, -0.05, 0.1]
q, _ = mech.to_model(p)
Mp = J.T @ dynamics.mass_matrix(mech.model, mech.data, q) @ J
print("J^T M J vs the sympy derivation:", np.abs(Mp - derivation.symbolic_mass_matrix(mech.params, p)).max())'''),
    new_markdown_cell("## Where the motors react: the root wrench\nAt rest upright, 1 N m at the left wheel "
                      "(F_a holding the load): the wrench the planar root must supply and the part the floor "
                      "contacts cannot (`lagrangian_zoo.supports`): none with the motors on link 1 (the "
                      "default), the moment TL + TR + Tm about the axle in the paper's arrangement (Q3 = 0)."),
    new_code_cell('''from lagrangian_zoo import supports

for variant in ("consistent", "paper"):
    m = lz.load("twip_extender", variant=variant)
    q, v = m.to_model([0.0, 0.0, 0.0, 0.0, 0.1])
    u = [1.0, 0.0, 0.0, (m.params["M2u"] + m.params["M"]) * m.params["g"]]
    print(variant, "->", supports.root_wrench(m, q, v, u, friction=False).describe())'''),
    new_markdown_cell("## lift_and_hold\nBalance, drive 1 m, raise the payload from 0.02 to 0.18 m and hold it, "
                      "with a 10 N push at L_d on link 2 at 6.5 s. The paper's five PID loops against an LQR on "
                      "the linearised model in paper coordinates."),
    new_code_cell('''runs = {c: lz.run_scenario(mech, "lift_and_hold", options={"controller": c})
        for c in ("pid", "lqr")}
fig, axes = plt.subplots(2, 2, figsize=(11, 6), sharex=True)
for c, tr in runs.items():
    x = 0.5 * (tr.p[:, 0] + tr.p[:, 1]) * mech.params["RW"]
    axes[0, 0].plot(tr.t, x, label=c)
    axes[0, 1].plot(tr.t, tr.p[:, 4], label=c)
    axes[1, 0].plot(tr.t, tr.p[:, 2], label=c + " theta1")
    axes[1, 0].plot(tr.t, tr.p[:, 3], "--", label=c + " theta2")
    axes[1, 1].plot(tr.t, tr.u[:, 0], label=c + " T_L")
    axes[1, 1].plot(tr.t, tr.u[:, 2], "--", label=c + " T_m")
for ax, yl in zip(axes.flat, ("x [m]", "Q [m]", "angle [rad]", "torque [N m]")):
    ax.set_ylabel(yl)
    ax.grid(True)
    ax.legend(fontsize=7)
for ax in axes[1]:
    ax.set_xlabel("t [s]")
for c, tr in runs.items():
    print(c, "max|theta1| %.3f  max|theta2| %.4f  x_end %.4f m  Q_end %.4f m  balance %.1e J" % (
        np.abs(tr.p[:, 2]).max(), np.abs(tr.p[:, 3]).max(), 0.5 * tr.p[-1, :2].sum() * mech.params["RW"],
        tr.p[-1, 4], tr.energy_balance_error()))'''),
    new_markdown_cell("## The paper's constants C3 ... C22\nInferred by matching eqs. 21-22 to the sum of the "
                      "component energies (eqs. 5-20). As printed, C8 is demanded with two values; the unused "
                      "C11, C17, C19 cannot be inferred."),
    new_code_cell('''printed, corrected = paper.infer_constants(False), paper.infer_constants(True)
for c in paper_terms.CONSTANTS:
    print(f"{c:4s} printed: {printed['values'].get(c, printed['conflicts'].get(c))}")
print("not consistent as printed:", list(printed["conflicts"]))
print("terms eq. 21 cannot hold (corrected energies):", corrected["unmatched"])
print("never used:", paper_terms.UNUSED_CONSTANTS)'''),
    new_markdown_cell("## Errata: every printed term against Pinocchio\nThe same as `lagrangian-zoo check "
                      "twip_extender`: energies, totals, the Lagrangian, the five equations of motion, the "
                      "generalised forces and the centre-of-mass formulas."),
    new_code_cell('''from lagrangian_zoo import crosscheck

report = crosscheck.run_check("twip_extender", n_states=30, seed=0)
print(report.to_table())'''),
    new_markdown_cell("## Damping study\nThe upright equilibrium's dominant eigenvalue against the joint damping "
                      "c_v, open loop and under the five PID loops (linearisation; the settling-time sweep over "
                      "c_v and c_c by simulation is `scripts/twip_extender_damping.py`, its results in the "
                      "model card)."),
    new_code_cell('''study = studies.damping_study(cv_values=(0.0, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0), simulate=False)
print(studies.damping_table(study))
fig = studies.plot_damping_study(study, OUT / "damping_study.png")'''),
    new_markdown_cell("## An offline replay page\nOne HTML file; it opens with no server and no network."),
    new_code_cell('''from lagrangian_zoo.replay import write_replay

runs["pid"].save(OUT / "lift_and_hold.npz")
write_replay(runs["pid"], OUT / "lift_and_hold.html")'''),
]
