"""Old import path of ``lagrangian_zoo.nullspace`` (null-space reduced dynamics), kept so that
existing code and notebooks keep working; new code imports ``lagrangian_zoo.nullspace``."""
from .nullspace import (PartitionBasis, constraint_drift, max_contact_slip, reduced_acceleration,  # noqa: F401
                        reduced_terms, simulate_reduced)
