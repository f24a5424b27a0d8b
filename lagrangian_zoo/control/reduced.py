"""Old import path of ``lagrangian_zoo.control.reduced_linearization`` (linearisation and state
feedback in paper coordinates and reduced velocities), kept so that existing code keeps working;
new code imports ``lagrangian_zoo.control.reduced_linearization``."""
from .reduced_linearization import (FEEDBACK_TOL, ReducedLinearization, ReducedModel,  # noqa: F401
                                    ReducedStateFeedback, angle_mask, coordinate_selection, design_linearization,
                                    linearize_reduced, mechanism_basis, reduced_balance_controller,
                                    reduced_feedforward, reduced_weights, wrap)
