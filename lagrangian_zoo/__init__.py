"""lagrangian-zoo: classical underactuated mechanisms in xacro/URDF, simulated with Pinocchio and
cross-checked against the closed-form Lagrangian equations of their papers.

>>> import lagrangian_zoo as lz
>>> lz.list_mechanisms()
>>> mech = lz.load("rotary_pendulum", m3=0.05)
>>> traj = lz.run_scenario(mech, "paper_torque_test")
"""
from .errors import ZooError
from .mechanism import Mechanism, list_mechanisms, load
from .run import run_scenario
from .trajectory import Trajectory

__version__ = "0.1.0"
__all__ = ["ZooError", "Mechanism", "list_mechanisms", "load", "run_scenario", "Trajectory", "__version__"]
