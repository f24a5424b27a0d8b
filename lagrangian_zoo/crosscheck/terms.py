"""What a mechanism supplies to the cross-check: its paper's printed terms, the corrections of
transcription typos, the modelling assumptions and the reference quantities.

This module imports neither numpy nor Pinocchio nor sympy: mechanism modules import only these data
types (``from ..crosscheck import Assumption, Correction, PrintedTerms, Term``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from ..errors import ModelError, ZooError

STATUSES = ("agrees", "paper typo", "modelling assumption", "unreadable", "unexplained")
KINDS = ("M", "C", "G", "Fv", "Q", "energy", "quantity")
DEFAULT_RANGES = {"rad": (-math.pi, math.pi), "m": (-1.0, 1.0), "velocity": (-5.0, 5.0),
                  "acceleration": (-10.0, 10.0), "input": (-1.0, 1.0)}


@dataclass(frozen=True)
class Term:
    """One printed term, named as in the paper (M11, C23, T1_22, G3, Ek2).

    kind: "M" (mass matrix entry), "C" (Coriolis/centrifugal matrix entry), "G" (gravity), "Fv"
    (friction), "Q" (generalised input force, right-hand side), "energy", or "quantity" (anything
    else the paper prints: a rotation-matrix entry, a COM or tip position, a constraint row, a
    reduced equation, a Jacobian entry), compared with ``PrintedTerms.references[reference]``.
    index: 1-based (row, col) for M and C, (row,) for vectors, () for energies and quantities.
    printed: the expression as printed, in sympy syntax over the coordinate names, the velocity
    names (``d`` + coordinate: dq1), the acceleration names (``dd`` + coordinate), the input names,
    the parameter names and any other symbol declared in ``PrintedTerms.ranges``; None if the paper
    does not print it (then it counts as 0, e.g. a C entry the paper uses but never defines).
    same_as: printed as "= <other term>" (e.g. M21 = M12); it then takes that term's expressions.
    energy: for kind "energy": "kinetic", "potential" or "lagrangian"; bodies: the URDF joints whose
    bodies it covers (() = all). Energies are compared up to a constant: each source minus its value
    at the reference state (at rest).
    unreadable: for a term the paper prints illegibly (printed=None): what can be read of it; a
    ``Correction(expr=...)`` must reconstruct it from the paper's definitions, and the term is
    "unreadable" (explained) when the reconstruction agrees with the references.
    reference: for kind "quantity": the key of its reference function in ``PrintedTerms.references``.
    group: for kind "quantity": terms with the same group share one error scale (the entries of a
    printed matrix, so that an entry that vanishes is judged against the matrix); "" = its own.
    """
    name: str
    kind: str
    index: tuple = ()
    printed: str | None = None
    equation: str = ""
    same_as: str | None = None
    energy: str = ""
    bodies: tuple = ()
    note: str = ""
    unreadable: str = ""
    reference: str | None = None
    group: str = ""


@dataclass(frozen=True)
class Correction:
    """The corrected form of a printed term: ``replace`` pairs (printed fragment, corrected fragment),
    each fragment occurring exactly once in the printed text, or a whole expression ``expr``.
    reason: why this is a transcription error (which equation or argument shows it), or for an
    unreadable term, from which definitions it is reconstructed.
    kind: "paper typo" (default) or "modelling assumption": the printed form is what the paper's
    model says, but the model the zoo uses differs on purpose (e.g. a constant inertia the paper
    lumps); a term whose correction of that kind agrees is then classified "modelling assumption"."""
    term: str
    reason: str
    replace: tuple = ()
    expr: str | None = None
    kind: str = "paper typo"

    def __post_init__(self):
        if self.kind not in ("paper typo", "modelling assumption"):
            raise ModelError(f"correction of {self.term}: kind {self.kind!r} is not allowed; allowed: "
                             f"'paper typo', 'modelling assumption'")

    def apply(self, printed: str | None) -> str:
        if self.expr is not None:
            return self.expr
        if printed is None:
            raise ModelError(f"correction of {self.term}: the term is not printed, give expr=")
        text = printed
        for old, new in self.replace:
            count = text.count(old)
            if count != 1:
                raise ModelError(f"correction of {self.term}: fragment {old!r} occurs {count} times "
                                 f"in {text!r}; it must occur exactly once")
            text = text.replace(old, new)
        return text


@dataclass(frozen=True)
class Assumption:
    """A simplification of the paper that the consistent rigid-body model does not make.

    variant: the model variant that reproduces it; neglected: the kinetic energy the paper leaves
    out (sympy syntax), checked against Pinocchio's kinetic energy of the consistent model minus
    that of the variant; "" for an assumption that is not about the kinetic energy (for example a
    simplified geometry seen only in "quantity" terms)."""
    name: str
    variant: str
    neglected: str = ""
    description: str = ""


@dataclass(frozen=True)
class Reading:
    """Another way to read an ambiguous transcription (a basis of a printed vector, a sign
    convention, the definitions of undefined symbols): ``build()`` returns the whole PrintedTerms
    as that reading gives them. The cross-check counts each reading's verdicts
    (``crosscheck.reading_counts``); the mechanism keeps the reading with the most printed terms
    agreeing and the fewest errata and lists the others with their counts in its model card."""
    name: str
    description: str
    build: object = None


@dataclass(frozen=True)
class PrintedTerms:
    """Everything the cross-check needs from a mechanism's paper.

    kinetic, potential: names of the energy terms whose corrected expressions sum to the paper's T
    and V (the energies the Euler-Lagrange terms are derived from); both may be empty for a paper
    whose printed terms are all of kind "quantity". dissipation: the paper's Rayleigh function D
    (Fv = dD/dq'); input_power: virtual power of the inputs (Q = dP/dq'); inputs: the input symbols
    in the order of the mechanism's actuators. special_states: name -> configuration (each is
    checked at rest and moving). reference: configuration at which energies are matched (default 0).
    ranges: symbol -> (low, high) for the random states (defaults: angles +-pi, lengths +-1 m,
    velocities +-5 /s, accelerations +-10 /s^2, inputs +-1); every free symbol that is not a
    coordinate, rate, acceleration, input or parameter must be declared here.
    reading: what the chosen reading of an ambiguous transcription is ("" if there is no choice);
    readings: the other readings (``Reading``), each with its own PrintedTerms.
    references: name -> fn(mech, values) -> float, the reference of each "quantity" term computed
    from Pinocchio on ``mech`` (called with the consistent model and with each assumption's
    variant); ``values`` maps every sampled symbol (coordinates, "d" + name rates, "dd" + name
    accelerations, inputs, the other symbols of ``ranges``) to its value at the state; parameters
    are in ``mech.params``.
    """
    source: str
    terms: tuple
    kinetic: tuple = ()
    potential: tuple = ()
    dissipation: str | None = None
    input_power: str | None = None
    inputs: tuple = ()
    corrections: tuple = ()
    assumptions: tuple = ()
    special_states: dict = field(default_factory=dict)
    reference: tuple | None = None
    ranges: dict = field(default_factory=dict)
    references: dict = field(default_factory=dict)
    reading: str = ""
    readings: tuple = ()
    # the paper's equations of motion when they are not derived from energies printed in the
    # paper's coordinates (``paper_equations``): {"lhs": EOM term names (linear in the accelerations),
    # "rhs": generalised-force term names, optional "as_printed": terms taken as printed (the paper's
    # assumptions its equations keep)}, in the paper's coordinates (otherwise the corrected texts are
    # used), or fn(mech) -> acceleration(p, pd, u) for a paper written in other variables
    equations: Any = None

    def term(self, name: str) -> Term:
        for t in self.terms:
            if t.name == name:
                return t
        raise ZooError(f"no printed term {name!r}; terms: {', '.join(t.name for t in self.terms)}")

    def correction(self, name: str) -> Correction | None:
        found = [c for c in self.corrections if c.term == name]
        return found[0] if found else None
