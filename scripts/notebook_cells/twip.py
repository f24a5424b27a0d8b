"""The twip's notebook: its cells (scripts/make_notebooks.py writes notebooks/twip.ipynb)."""
from nbformat.v4 import new_code_cell, new_markdown_cell

from lagrangian_zoo.mechanisms import get

from ._common import SETUP

PAPER = get("twip").reference_markdown()   # the spec's citation, so the notebook cannot drift from it

CELLS = [
    new_markdown_cell(f"""# Two-wheeled self-balancing robot (twip)

A platform on two wheels that roll without slipping, and a body pitching about the axle, from {PAPER}
Default parameters: NXTway-GS. Model card: `robots/twip/README.md`.

This notebook builds the model, simulates the figure-eight `drive` (balance + tracking), checks that the
contact points do not slip, prints the slides' term table and the controllability analysis, and writes an
offline replay page."""),
    new_code_cell(SETUP),
    new_markdown_cell("## Build\nVariants `consistent` (= `body_motors`, the default: motors in the pitching "
                      "body, as NXTway-GS) and `slides` (the slides' assumption: motors between wheel and the "
                      "non-pitching platform). Rolling is one `RollingWheel` constraint per wheel; the reduced "
                      "velocities are (v, omega, alpha_dot)."),
    new_code_cell('''mech = lz.load("twip")
plant = mech.plant()
print(mech.model.nq, mech.model.nv, mech.joint_names)
print({k: mech.params[k] for k in ("r", "d", "m", "l")})
q0, v0 = mech.to_model([0, 0, 0, 0, 0, 0.1])
S = mech.reduced_basis().matrix(plant, q0)
print("A S = 0:", np.abs(plant.constraint_matrix(q0) @ S).max())'''),
    new_markdown_cell("## Drive a figure eight\nLQR in (s, theta, alpha, v, omega, alpha_dot) at 4 ms with "
                      "feed-forward torques; 20 s, one eight."),
    new_code_cell('''from lagrangian_zoo.nullspace import max_contact_slip

sc = mech.spec.scenario("drive", mech)
traj = lz.run_scenario(mech, sc)
x_ref, y_ref, _ = sc.reference.pose(traj.t)
err = np.hypot(traj.p[:, 0] - x_ref, traj.p[:, 1] - y_ref)
print(f"tracking error max {err.max():.4f} m; max |alpha| {np.abs(traj.p[:, 5]).max():.4f} rad")
print(f"max contact-point slip {max_contact_slip(plant, traj.q, traj.v):.2e} m/s")
fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(x_ref, y_ref, "k--", label="reference")
ax.plot(traj.p[:, 0], traj.p[:, 1], label="robot")
ax.set_aspect("equal")
ax.set_xlabel("x [m]")
ax.set_ylabel("y [m]")
ax.legend()'''),
    new_markdown_cell("## Where the motors react: the root wrench\nAt rest upright with 0.1 N m at each "
                      "wheel, the wrench the planar root must supply (`lagrangian_zoo.supports`) and the part "
                      "the floor contacts cannot: none for the default, the moment tau_r + tau_l about the "
                      "axle for the slides' arrangement (a sky-hook)."),
    new_code_cell('''from lagrangian_zoo import supports

for variant in ("consistent", "slides"):
    m = lz.load("twip", variant=variant)
    q, v = m.to_model([0.0] * 6)
    print(variant, "->", supports.root_wrench(m, q, v, [0.1, 0.1], friction=False).describe())'''),
    new_markdown_cell("## The slides' terms against Pinocchio\nEvery printed term (constraint rows, S, "
                      "energies, generalised forces, the three reduced equations, the first-order form) "
                      "against Pinocchio's null-space dynamics. Same table: `lagrangian-zoo check twip`."),
    new_code_cell('''from lagrangian_zoo import crosscheck

report = crosscheck.run_check("twip", n_states=60, seed=0)
print(report.to_table())'''),
    new_markdown_cell("## Controllability\nKalman ranks at upright (full, paper coordinates + nu, the "
                      "controller's coordinates) and the accessibility rank from Lie brackets. Same: "
                      "`lagrangian-zoo controllability twip`."),
    new_code_cell('''from lagrangian_zoo.control.accessibility import controllability_report

rep = controllability_report(mech, n_states=2)
for key, r in rep["linear"].items():
    print(key, r["rank"], "of", r["n"], r.get("uncontrollable", ""))
for s in rep["nonlinear"]["samples"]:
    print(s["state"], "accessibility rank", s["rank"], "of", s["n"])'''),
    new_markdown_cell("## An offline replay page\nThe robot on the floor grid, its path traced (the spec's "
                      "`replay_traces`); one HTML file, no server."),
    new_code_cell('''from lagrangian_zoo.replay import write_replay

write_replay(traj, OUT / "twip_drive.html", fps=20)'''),
]
