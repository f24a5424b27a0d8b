"""Events of the single-trajectory adaptive integrator (``simulate.adaptive``): exact stick-slip
Coulomb friction (a mode per Coulomb velocity, switched at terminal events) and the switching
surfaces of force elements (a contact closing, an end stop reached).

Exact stick-slip (``Plant(coulomb="exact")``). Each velocity with Coulomb friction mu_i > 0 has a
mode: sliding (+1 / -1: friction -mu_i * mode, a constant force, so the right-hand side is smooth
while the mode holds) or stuck (0: v_i held at exactly 0 by a constraint row in the KKT system; its
multiplier is the holding force). DOP853 is stopped by terminal events and the mode switched there:
  sliding -> 0:   event mode_i * v_i + SLIP_ZERO = 0 (falling): the joint stopped (its velocity
                  reversed by 1e-12). v_i is set to exactly 0 and
                  ``Plant.stick_slip_mode`` decides: it sticks if the holding force is within
                  [-mu_i, mu_i], else slides on in the direction the other forces push it;
  stuck -> slide: event mu_i - |holding force_i| = 0 (falling): the load exceeds the static limit;
                  the joint slides in the direction of the load (mode -sign(holding force)).
At every restart (start, input breakpoints, events) the stuck joints are re-checked, so a held
input that steps past the limit releases them at the step. A stuck joint keeps v_i = 0 and q_i
exactly (its rate is identically zero in the ODE). Friction work is -b v^2 - mu |v| while sliding
and zero while stuck, so the energy balance holds exactly as with the regularised law.
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

# a mode switching this many times at one instant without time advancing is a Zeno point
MAX_EVENTS_AT_ONE_TIME = 50
# a sliding joint has stopped when its velocity has reversed by this much [rad/s or m/s]: a joint
# released at v = 0 starts exactly on the root of mode * v, which scipy's root finder would return
# at once if the joint stops again within the first step; the velocity is then reset to exactly 0
SLIP_ZERO = 1e-12


def stick_slip_events(plant, rhs, q_a, mode, u_fn):
    """Terminal events of the exact Coulomb model, one per Coulomb velocity (``plant.coulomb_index``
    order): mode_i * v_i for a sliding one (falls through 0 when it stops); mu_i - |holding force|
    for a stuck one (falls through 0 when the load exceeds the static limit)."""
    nv = plant.nv
    stuck = list(plant.coulomb_index[mode[plant.coulomb_index] == 0])
    mu = plant._coulomb
    events = []
    for i in plant.coulomb_index:
        if mode[i] != 0:
            def ev(tt, yy, i=i, s=mode[i]):
                return s * yy[nv + i] + SLIP_ZERO
        else:
            k = stuck.index(i)

            def ev(tt, yy, i=i, k=k):
                q = pin.integrate(plant.model, q_a, yy[:nv])
                v = yy[nv:2 * nv]
                hold = plant.evaluate_stick(q, v, u_fn(tt, q, v), tt, mode)[4]
                return mu[i] - abs(hold[k])
        ev.terminal, ev.direction = True, -1
        events.append(ev)
    return events


def surface_sides(plant, q, v, sides, crossed):
    """The side of each switching surface at a restart: the sign of its function where that is not 0,
    except for the surfaces just crossed (``crossed``), which keep the side they were crossed to (at
    the event the function is zero to round-off, of either sign)."""
    g = plant.switching(q, v)
    new = sides.copy()
    for i in np.flatnonzero(g != 0.0):
        if i not in crossed:
            new[i] = 1.0 if g[i] > 0 else -1.0
    return new


def switching_events(plant, q_a, sides):
    """Terminal events where a force element's law changes branch (``Plant.switching``): surface i
    fires when its function leaves the side the state is on. One evaluation of all surfaces serves
    every event function at the same state (scipy calls them one by one)."""
    nv = plant.nv
    memo = {}

    def values(yy):
        key = yy[:2 * nv].tobytes()
        if key not in memo:
            memo.clear()
            memo[key] = plant.switching(pin.integrate(plant.model, q_a, yy[:nv]), yy[nv:2 * nv])
        return memo[key]

    events = []
    for i, side in enumerate(sides):
        def ev(tt, yy, i=i):
            return values(yy)[i]
        ev.terminal, ev.direction = True, -side
        events.append(ev)
    return events


def switch_mode(plant, mode, fired, y_end, q_a, t, u_fn, nv):
    """The mode after the events ``fired`` (positions in ``plant.coulomb_index``): a stuck joint
    whose load reached its limit slides in the load's direction (and is not re-stuck at the
    restart: returned as ``released``); a sliding joint that stopped is left for the restart's
    stick test (mode 0)."""
    mode = mode.copy()
    released = []
    q = pin.integrate(plant.model, q_a, y_end[:nv])
    v = y_end[nv:2 * nv]
    hold = None
    stuck = list(plant.coulomb_index[mode[plant.coulomb_index] == 0])
    for k in fired:
        i = int(plant.coulomb_index[k])
        if mode[i] != 0:
            mode[i] = 0.0           # stopped: the restart decides stick or reverse
        else:
            if hold is None:
                hold = plant.evaluate_stick(q, v, u_fn(t, q, v), t, mode)[4]
            mode[i] = -np.sign(hold[stuck.index(i)]) or 1.0
            released.append(i)
    return mode, tuple(released)
