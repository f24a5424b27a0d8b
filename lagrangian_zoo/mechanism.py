"""Loading a mechanism: parameters -> xacro -> URDF -> validated Pinocchio model."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from . import mechanisms
from .errors import ModelError, unknown
from .joints import joint_slot
from .spec import MechanismSpec
from .urdf_build import build_urdf
from .validation import validate_finite_numbers, validate_inertias, validate_mass_matrix, validate_urdf_text

if TYPE_CHECKING:
    from .plant import Plant


@dataclass
class Mechanism:
    """A loaded mechanism. ``params`` are the resolved SI values used to build ``urdf``."""
    spec: MechanismSpec
    variant: str
    params: dict
    urdf: str
    model: pin.Model
    data: pin.Data = field(repr=False)

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def joint_names(self) -> list[str]:
        return list(self.model.names[1:])

    @property
    def coordinates(self):
        return self.spec.coordinates

    def input_matrix(self) -> np.ndarray:
        """B (nv x nu): actuator input k drives the velocity of joint ``spec.actuated[k]`` (unless the
        spec gives its own ``input_map``, e.g. motors whose torque reacts on a moving body)."""
        if self.spec.input_map is not None:
            B = np.asarray(self.spec.input_map(self), dtype=float)
            if B.shape != (self.model.nv, len(self.spec.actuated)):
                raise ModelError(f"{self.name}: input_map gives B of shape {B.shape}; expected "
                                 f"{(self.model.nv, len(self.spec.actuated))}")
            return B
        B = np.zeros((self.model.nv, len(self.spec.actuated)))
        for k, joint in enumerate(self.spec.actuated):
            B[joint_slot(self.model, joint, purpose="an actuator of input_matrix").idx_v, k] = 1.0
        return B

    def plant(self, friction: bool = True, elements=(), constraints=(), **kwargs) -> "Plant":
        """The mechanism's Plant: its own force elements and constraints (spec.plant_extras) plus
        ``elements`` and ``constraints`` given here (e.g. a scenario's push)."""
        from .plant import Plant  # here: loading a model (`lagrangian-zoo urdf`) needs no scipy
        extras = self.spec.plant_extras(self) if self.spec.plant_extras else {}
        kwargs = {**getattr(self.spec, "plant_options", {}), **kwargs}
        return Plant(self.model, B=self.input_matrix(), friction=friction,
                     elements=[*extras.get("elements", ()), *elements],
                     constraints=[*extras.get("constraints", ()), *constraints], **kwargs)

    def reduced_basis(self):
        """The null-space basis of the mechanism's velocity constraints whose coordinates are its
        declared reduced velocities (``spec.reduced_velocities``): v = S(q) nu."""
        from .nullspace import PartitionBasis
        if not self.spec.reduced_velocities:
            raise ModelError(f"{self.name} declares no reduced velocities (it has no velocity constraints)")
        rv = self.spec.reduced_velocities
        return PartitionBasis.from_joints(self.model, [(j, c) for j, c, _ in rv], names=[n for _, _, n in rv])

    def to_model(self, p, pd=None):
        return self.coordinates.to_model(self.model, p, pd)

    def from_model(self, q, v=None):
        return self.coordinates.from_model(self.model, q, v)

    def with_variant(self, variant: str) -> "Mechanism":
        return load(self.spec, variant=variant, **{k: self.params[k] for k in self._overrides})

    _overrides: tuple = ()

    # loaders for other tools, one signature (lagrangian_zoo.backends); optional ones raise
    # BackendError naming the install command
    def robot_wrapper(self):
        """pinocchio.RobotWrapper: model (root joint, gravity), visual and collision geometry models."""
        from .backends import robot_wrapper
        return robot_wrapper(self)

    def yourdfpy(self):
        """yourdfpy.URDF with its scene graph (``.scene`` is a trimesh scene)."""
        from .backends import yourdfpy_urdf
        return yourdfpy_urdf(self)

    def mujoco(self):
        """mujoco.MjModel of the exported MJCF (needs the ``mujoco`` extra)."""
        from .mjcf import mujoco_model
        return mujoco_model(self)

    def mjcf(self, **kwargs):
        """The MJCF export (``lagrangian_zoo.mjcf.MjcfExport``: .xml, .omitted, .approximated)."""
        from .mjcf import export_mjcf
        return export_mjcf(self, **kwargs)


def build_mechanism_urdf(spec: MechanismSpec, params: dict, variant: str) -> str:
    if variant not in spec.variants:
        raise unknown(f"variant of {spec.name}", variant, spec.variants)
    args = {p.name: params[p.name] for p in spec.parameters if p.target == "xacro"}
    args.update(spec.variants[variant])
    return build_urdf(spec.xacro, args)


ROOT_JOINTS = {"free_flyer": pin.JointModelFreeFlyer, "planar": pin.JointModelPlanar}


def build_model(urdf: str, root_joint: str | None = None, name: str = "model") -> pin.Model:
    """Pinocchio model of URDF text, with an optional root joint (free-flyer: nq 7, nv 6)."""
    if root_joint is not None and root_joint not in ROOT_JOINTS:
        raise unknown("root joint", root_joint, ROOT_JOINTS)
    try:
        if root_joint is None:
            return pin.buildModelFromXML(urdf)
        return pin.buildModelFromXML(urdf, ROOT_JOINTS[root_joint]())
    except Exception as exc:  # Pinocchio raises RuntimeError/ValueError on URDF it cannot take
        raise ModelError(f"Pinocchio cannot build {name} from its URDF: {exc}") from None


def load(name: "str | MechanismSpec", variant: str = "consistent", **overrides) -> Mechanism:
    """Load mechanism ``name`` (a registered name, or a MechanismSpec of your own) with parameter
    ``overrides`` (SI units), validated.

    >>> mech = load("rotary_pendulum", m3=0.05)
    """
    spec = name if isinstance(name, MechanismSpec) else mechanisms.get(name)
    params = spec.resolve(overrides)
    try:
        urdf = build_mechanism_urdf(spec, params, variant)
        validate_urdf_text(urdf, spec.name)
        validate_finite_numbers(urdf, spec.name)
        model = build_model(urdf, spec.root_joint, spec.name)
        validate_inertias(model, spec.variant_allow.get(variant, frozenset()))
        validate_mass_matrix(model)  # no motion without inertia (e.g. a massless link on a joint)
    except ModelError as exc:
        if not overrides:
            raise
        shown = ", ".join(f"{k} = {v!r}" for k, v in overrides.items())
        raise ModelError(f"{spec.name} with {shown}: {exc}") from None  # the values that made the model
    for p in spec.parameters:
        if p.target == "model" and p.name != "g":
            raise ModelError(f"{spec.name}: parameter {p.name!r} has target 'model', but the loader only "
                             f"applies 'g'; pass it to xacro (target 'xacro') or apply it in plant_extras")
    if "g" in params:
        model.gravity.linear = np.array([0.0, 0.0, -params["g"]])
    mech = Mechanism(spec=spec, variant=variant, params=params, urdf=urdf, model=model, data=model.createData())
    mech._overrides = tuple(overrides)
    apply_armature(mech)
    return mech


def apply_armature(mech: Mechanism) -> None:
    """Write the spec's joint armature (``MechanismSpec.armature``: fn(mech) -> {joint: value}) into
    ``mech.model.armature``; ModelError naming the joint for a value that is not a finite number >= 0."""
    if mech.spec.armature is None:
        return
    for joint, value in mech.spec.armature(mech).items():
        slot = joint_slot(mech.model, joint, purpose="a joint armature")
        try:
            x = float(value)
        except (TypeError, ValueError):
            x = float("nan")
        if not (np.isfinite(x) and x >= 0):
            raise ModelError(f"{mech.name}: armature of joint {joint!r} = {value!r}; allowed: a finite number >= 0 "
                             f"(kg m^2, kg for a prismatic joint)")
        mech.model.armature[slot.idx_v] = x


def list_mechanisms() -> list[str]:
    return mechanisms.names()
