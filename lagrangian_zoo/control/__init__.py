"""Generic control core: linearisation, LQR, energy swing-up, PID, saturation and switching.

Controllers are plain objects called as ``u = controller(t, q, v)`` (q, v: Pinocchio state; u: one
entry per actuator) and run under ``inputs.ZeroOrderHold(controller, period)`` at a control rate, or
continuously (``inputs.Continuous``) when memoryless. A mechanism supplies only its data (equilibria
in SPEC, which joint is the passive pendulum, limits and weights).
"""
from .linearize import (Linearization, controllability_rank, count_unstable, equilibrium_configuration,
                        equilibrium_names, linearize, linearize_mechanism, state_deviation)
from .lqr import LQRDesign, StateFeedback, check_weights, lqr, lqr_controller
from .pid import PID, PIDLoop
from .saturation import Saturated, check_limits, saturate
from .swing_up import EnergySwingUp, PassiveEnergy
from .switching import NearEquilibrium, Outside, Switching
from .disturbance import FramePush as FramePush, JointTorquePulse  # "as": re-exported
from .pfl import CollocatedPFL
from .recipes import balance_controller, bryson_weights, default_weights, swing_up_and_balance
from .reduced_linearization import (ReducedLinearization, ReducedModel, ReducedStateFeedback, coordinate_selection,
                                    linearize_reduced, reduced_balance_controller, reduced_feedforward,
                                    reduced_weights)
from .joint_pd import JointPD

__all__ = ["Linearization", "controllability_rank", "count_unstable", "equilibrium_configuration",
           "equilibrium_names", "linearize", "linearize_mechanism", "state_deviation", "LQRDesign",
           "StateFeedback", "check_weights", "lqr", "lqr_controller", "PID", "PIDLoop", "Saturated",
           "check_limits", "saturate", "EnergySwingUp", "PassiveEnergy", "NearEquilibrium", "Outside", "Switching",
           "JointTorquePulse", "CollocatedPFL", "balance_controller", "bryson_weights", "default_weights",
           "swing_up_and_balance", "ReducedLinearization", "ReducedModel", "ReducedStateFeedback",
           "coordinate_selection", "linearize_reduced", "reduced_balance_controller", "reduced_feedforward",
           "reduced_weights", "JointPD"]
