"""The rail vehicle's notebook: its cells (scripts/make_notebooks.py writes notebooks/rail_vehicle.ipynb)."""
from nbformat.v4 import new_code_cell, new_markdown_cell

from ._common import SETUP

CELLS = [
    new_markdown_cell("""# Rail vehicle: car body, bolsters, bogies, wheelsets (37 DOF)

From *Rail Vehicle Modelling and Simulation using Lagrangian Method* (journal article), with the
Manchester benchmark vehicle 1 (Iwnicki 1998). Model card: `robots/rail_vehicle/README.md`.

Each of the nine bodies hangs from the track frame on its own chain of joints; the suspension is a set of
3-D spring-damper elements between attachment frames, the wheel-rail contact a stiff Hertz spring plus
Kalker's linear creep forces. This notebook finds the static equilibrium, prints the modes, plots the
damping of the least-damped mode against speed (hunting), and replays a lateral kick above the critical
speed."""),
    new_code_cell(SETUP),
    new_code_cell('''import pinocchio as pin
from lagrangian_zoo import modes
from lagrangian_zoo.mechanisms.rail_vehicle.model import contact_elements, index

mech = lz.load("rail_vehicle")            # V = 30 m/s, conicity 0.15
print(mech.model.nq, "coordinates:", ", ".join(mech.coordinates.names))
print({k: round(mech.params[k], 1) for k in ("N0", "kc", "f11", "f22")})'''),
    new_markdown_cell("## Static equilibrium\nNewton on gravity and the force elements; the eight wheel loads sum "
                      "to the weight."),
    new_code_cell('''plant = mech.plant()
q_eq = modes.static_equilibrium(plant, pin.neutral(mech.model))
data = mech.model.createData()
pin.computeJointJacobians(mech.model, data, q_eq)
pin.updateFramePlacements(mech.model, data)
Fz = [e.bind(mech.model).forces(mech.model, data, np.zeros(mech.model.nv), 0.0)[0][2]
      for e in contact_elements(mech.params)]
p = mech.params
print("sum of F_Z:", round(sum(Fz), 1), "N; weight:", round(p["g"] * (p["m_c"] + 2 * p["m_b"] + 2 * p["m_bf"]
                                                                       + 4 * p["m_w"]), 1), "N")
p_eq = mech.from_model(q_eq)[0]
print("car body sag z1 =", round(p_eq[index("z1")], 4), "m")'''),
    new_markdown_cell("## Modes about the static equilibrium\n"
                      "The same table: `lagrangian-zoo modes rail_vehicle`."),
    new_code_cell('''system, table = modes.modal_analysis(mech, q_eq=q_eq)
print(f"{'#':>3} {'f [Hz]':>9} {'zeta':>7}  body / direction")
for k, m in enumerate(table[:20], 1):
    print(f"{k:>3} {m.frequency_hz:9.3f} {m.damping_ratio:7.3f}  {m.body} {m.direction}")'''),
    new_markdown_cell("## Hunting: least damping against speed\nThe linear critical speed is where the "
                      "least-damped eigenvalue crosses the imaginary axis "
                      "(`lagrangian-zoo critical-speed rail_vehicle --conicity 0.15 --plot damping.png`)."),
    new_code_cell('''speeds = np.linspace(30, 110, 7)
fig, ax = plt.subplots(figsize=(7, 4))
for lam in (0.1, 0.15, 0.2):
    sweep = modes.stability_sweep(modes.with_parameters(mech, lam=lam), "V", speeds, q_eq=q_eq)
    ax.plot(speeds, [r["min_damping_ratio"] for r in sweep], "o-", label=f"conicity {lam}")
ax.axhline(0, color="k", lw=0.8)
ax.set_xlabel("speed [m/s]")
ax.set_ylabel("least damping ratio")
ax.legend()
ax.grid(True)
vc, _ = modes.critical_value(mech, "V", np.linspace(60, 100, 5))
print(f"critical speed at conicity 0.15: {vc:.1f} m/s = {3.6 * vc:.0f} km/h")'''),
    new_markdown_cell("## A lateral kick above the critical speed\nThe front wheelset starts 2 mm to the left at "
                      "1.1 x the critical speed; the bogie hunts with growing amplitude (no flange in this linear "
                      "contact model). The replay page draws the two rails and sleepers running past."),
    new_code_cell('''from lagrangian_zoo.replay import write_replay

kick = lz.run_scenario(mech, "lateral_kick_above", t_final=1.5)
fig, ax = plt.subplots(figsize=(8, 3.5))
for name in ("y6", "y7", "y4", "y1"):
    ax.plot(kick.t, 1000 * kick.p[:, index(name)], label=name)
ax.set_xlabel("t [s]")
ax.set_ylabel("lateral [mm]")
ax.legend()
ax.grid(True)
write_replay(kick, OUT / "lateral_kick_above.html")'''),
    new_markdown_cell("## The paper's printed terms\nEq. 26's kinetic energy and eqs. 35-36 split into their "
                      "spring and damper terms, against the suspension's quadratic form about the unloaded "
                      "position (`lagrangian-zoo check rail_vehicle`)."),
    new_code_cell('''from lagrangian_zoo import crosscheck

report = crosscheck.run_check(mech, n_states=12, seed=0)
for t in report.terms:
    if t.term.startswith(("K1", "E12", "D12", "E24", "D24")):
        print(f"{t.term:9s} {t.status:21s} {t.assumption or ''}")'''),
]
