"""lagrangian-zoo: classical underactuated mechanisms in xacro/URDF, simulated with Pinocchio and
cross-checked against the closed-form Lagrangian equations of their papers.

>>> import lagrangian_zoo as lz
>>> lz.list_mechanisms()
>>> mech = lz.load("rotary_pendulum", m3=0.05)
>>> traj = lz.run_scenario(mech, "paper_torque_test")
"""
from ._lazy import lazy_exports
from .errors import ZooError

# imported on first use, so that `lagrangian-zoo --help` and `list` need not import Pinocchio and scipy
__getattr__, __dir__ = lazy_exports(__name__, {"Mechanism": ".mechanism", "list_mechanisms": ".mechanism",
                                              "load": ".mechanism", "run_scenario": ".run",
                                              "Trajectory": ".trajectory"})

__version__ = "0.1.0"
__all__ = ["ZooError", "Mechanism", "list_mechanisms", "load", "run_scenario", "Trajectory", "__version__"]
