"""The rotary pendulum's notebook: its cells (scripts/make_notebooks.py writes notebooks/rotary_pendulum.ipynb)."""
from nbformat.v4 import new_code_cell, new_markdown_cell

from lagrangian_zoo.mechanisms import get

from ._common import SETUP

PAPER = get("rotary_pendulum").reference_markdown()   # the spec's citation, so the notebook cannot drift from it

CELLS = [
    new_markdown_cell(f"""# Rotary inverted pendulum

Two horizontal arms and a pendulum, 3 DOF, from {PAPER} Model card: `robots/rotary_pendulum/README.md`.

This notebook generates a URDF with custom parameters, simulates the paper's torque test, plots q(t),
exports an offline replay page, and cross-checks the paper's printed equations against Pinocchio."""),
    new_code_cell(SETUP),
    new_markdown_cell("## A URDF with your own parameters\nAny parameter of Table 1 can be overridden "
                      "(SI units); derived ones (l3 = L3/2) follow unless set. The model is validated on load."),
    new_code_cell('''custom = lz.load("rotary_pendulum", m3=0.05, L3=0.4)
(OUT / "rotary_pendulum_custom.urdf").write_text(custom.urdf)
print(custom.model.nq, custom.model.nv, custom.joint_names)
print({k: custom.params[k] for k in ("m3", "L3", "l3")})'''),
    new_markdown_cell("## The paper's torque test (section 4)\n"
                      "tau1 = 0.15 N m on arm 1 for 1 s, then tau2 = 0.13 N m on arm 2 for 1 s; "
                      "the pendulum starts upright at rest."),
    new_code_cell('''mech = lz.load("rotary_pendulum")
traj = lz.run_scenario(mech, "paper_torque_test")
traj.save(OUT / "paper_torque_test.npz")
traj.final()'''),
    new_code_cell('''fig, ax = plt.subplots(figsize=(8, 4))
for k, name in enumerate(traj.coordinate_names):
    ax.plot(traj.t, traj.p[:, k], label=name)
ax.set_xlabel("t [s]")
ax.set_ylabel("angle [rad]")
ax.legend()
ax.grid(True)
balance = traj.energy_balance_error()
print(f"energy balance |E(t) - E(0) - W(t)| <= {balance:.2e} J")'''),
    new_markdown_cell("## An offline replay page\n"
                      "One HTML file, meshcat's viewer inlined; it opens with no server and no network."),
    new_code_cell('''from lagrangian_zoo.replay import write_replay

info = write_replay(traj, OUT / "paper_torque_test.html")
info'''),
    new_markdown_cell("""## Cross-check: the paper's printed terms against Pinocchio
Each printed term of eqs. 5-16 is evaluated three ways at 200 seeded random states and special ones:
as printed, from the paper's own energies (sympy Euler-Lagrange, obvious typos corrected), and from the
URDF (Pinocchio). Status: *agrees* (within 1e-9 relative), *paper typo* (a corrected expression
agrees), *modelling assumption* (the paper's energy neglects something; the `paper_assumptions`
variant reproduces it), *unexplained*. The same table: `lagrangian-zoo check rotary_pendulum`."""),
    new_code_cell('''from lagrangian_zoo import crosscheck

report = crosscheck.run_check("rotary_pendulum", n_states=200, seed=0)
print(report.to_table())'''),
    new_code_cell('''ax = crosscheck.plot_discrepancies(report)
ax.figure.savefig(OUT / "crosscheck.png", dpi=80)'''),
    new_markdown_cell("The same comparison over a whole motion: the paper's corrected equations, derived by sympy "
                      "without Pinocchio, integrated here by a plain RK4, against the simulator running the URDF "
                      "variant that makes the paper's assumptions, and the physically consistent model."),
    new_code_cell('''paper_mech = lz.load("rotary_pendulum", variant="paper_assumptions")
f = crosscheck.paper_equations(paper_mech)


def g(y):  # the first second of the torque test: tau1 = 0.15 N m
    return np.concatenate([y[3:], f(y[:3], y[3:], [0.15, 0.0])])


x, dt = np.zeros(6), 1e-3
for _ in range(1000):
    k1 = g(x)
    k2 = g(x + dt / 2 * k1)
    k3 = g(x + dt / 2 * k2)
    k4 = g(x + dt * k3)
    x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
paper_variant = lz.run_scenario(paper_mech, "paper_torque_test", t_final=1.0)
consistent = lz.run_scenario(mech, "paper_torque_test", t_final=1.0)
print("paper equations      :", np.round(x[:3], 6))
print("URDF paper variant   :", np.round(paper_variant.p[-1], 6))
print("URDF consistent model:", np.round(consistent.p[-1], 6))'''),
    new_markdown_cell("""## Swinging up and balancing
The paper's title promises both; here they are. Linearisation about the upright equilibrium (from
Pinocchio's analytical ABA derivatives, damping included), then Åström and Furuta's energy swing-up
handing over to LQR, under the paper's torques as limits. Same numbers:
`lagrangian-zoo linearize rotary_pendulum --at upright`."""),
    new_code_cell('''from lagrangian_zoo import control

lin = control.linearize_mechanism(mech, "upright")
print("open-loop poles:", np.round(lin.poles(), 3))
print("controllability rank:", lin.controllability_rank(), "of", lin.nx)'''),
    new_code_cell('''swing = lz.run_scenario(mech, "swing_up_and_balance", options={"torque_limits": [0.15, 0.13]})
fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
a1.plot(swing.t, np.angle(np.exp(1j * swing.p[:, 2])), label="q3 (wrapped)")
a1.axhline(0.05, ls=":", c="k")
a1.axhline(-0.05, ls=":", c="k")
a1.set_ylabel("pendulum [rad]")
a1.legend()
for k, name in enumerate(swing.input_names):
    a2.plot(swing.t, swing.u[:, k], label=f"torque on {name}")
a2.set_ylabel("torques [N m]")
a2.legend()
a2.set_xlabel("t [s]")
write_replay(swing, OUT / "swing_up_and_balance.html")
print("peak torques:", np.abs(swing.u).max(axis=0))'''),
]

