"""lagrangian-zoo: classical underactuated mechanisms in xacro/URDF, simulated with Pinocchio and
cross-checked against the closed-form Lagrangian equations of their papers.

>>> import lagrangian_zoo as lz
>>> lz.list_mechanisms()
>>> mech = lz.load("rotary_pendulum", m3=0.05)
>>> traj = lz.run_scenario(mech, "paper_torque_test")
"""
from typing import TYPE_CHECKING

from ._lazy import lazy_exports
from .errors import ZooError

if TYPE_CHECKING:  # for type checkers and the API docs (griffe); at run time they load on first use
    from .mechanism import Mechanism, list_mechanisms, load
    from .run import run_scenario
    from .trajectory import Trajectory

# imported on first use, so that `lagrangian-zoo --help` and `list` need not import Pinocchio and scipy
__getattr__, __dir__ = lazy_exports(__name__, {"Mechanism": ".mechanism", "list_mechanisms": ".mechanism",
                                              "load": ".mechanism", "run_scenario": ".run",
                                              "Trajectory": ".trajectory"})

__version__ = "0.1.0"
__all__ = ["ZooError", "Mechanism", "list_mechanisms", "load", "run_scenario", "Trajectory", "__version__"]
