"""Force elements: springs and dampers between bodies, joint springs, external forces at frames.

Each element maps to a generalised force by the Jacobian transpose (virtual work): a force f applied
at a point with linear Jacobian J contributes J^T f. Kinematics (joint Jacobians, frame placements)
must be current: ``Plant`` computes them once per evaluation for all elements.

Element protocol (what ``Plant`` calls; forces in N m or N per velocity coordinate, V in J):
  ``bind(model) -> self``            resolve frame/joint names once (raise ZooError if unknown);
  ``generalized_force(model, data, q, v, t) -> (nv,)``   the element's total generalised force;
  ``potential_energy(model, data, q) -> float``          its stored energy V (0 if none);
  ``stores_energy``                  True when the force at v = 0 is -dV/dq of that potential
                                     (springs), so that ``Plant.energy`` holds V and ``Plant.powers``
                                     counts only the rest (dampers) as dissipated power; False when
                                     all its work is external (then V = 0);
  optional ``generalized_forces(model, data, q, v, t) -> (total, conservative)``  for elements that
                                     store energy: both in one pass, conservative = the force at
                                     v = 0; without it the Plant evaluates ``generalized_force``
                                     a second time at v = 0;
  optional ``breakpoints(t0, t1) -> list``  times in (t0, t1) where the force switches (pushes);
  optional ``switching(model, data, q, v) -> (k,)``  for a force that is not smooth in the state
                                     (contact onset, lift-off clipping): k continuous functions whose
                                     signs change exactly where the force law changes branch; the
                                     adaptive integrator ends a step there (``simulate``), because
                                     DOP853's error estimate assumes a smooth right-hand side.

Files, by element family: ``springs`` (SpringDamper, JointSpring, Bushing), ``joints``
(RelativeJointFriction, EndStop), ``external`` (ExternalForce, GroundContact); the frames and
Jacobians they act through: ``frames``.
"""
from __future__ import annotations

from .external import ExternalForce, GroundContact
from .frames import WORLD, _frame_id, _frame_jacobian, _point_jacobian
from .joints import EndStop, RelativeJointFriction
from .springs import Bushing, JointSpring, SpringDamper, _skew

__all__ = ["SpringDamper", "JointSpring", "Bushing", "RelativeJointFriction", "EndStop", "ExternalForce",
           "GroundContact", "WORLD", "_frame_id", "_frame_jacobian", "_point_jacobian", "_skew"]
