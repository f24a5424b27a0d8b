"""Cross-check of a paper's printed equations of motion, term by term, against two references.

At the same states, in the paper's own coordinates, three sources are evaluated:

1. ``printed``: the paper's terms as transcribed, typos and all (and, where a typo is found, the
   corrected expression the mechanism module supplies);
2. ``energy``: the Euler-Lagrange terms derived with sympy from the paper's own energies after
   correcting only the listed transcription typos (``lagrangian_zoo.symbolic``);
3. ``urdf``: Pinocchio on the mechanism's model (CRBA, nonlinear effects, generalised gravity, RNEA
   derivatives, per-body energies, the library's friction model and input matrix), mapped to the
   paper's coordinates by the mechanism's coordinate map: M_p = J^T M J, forces f_p = J^T f; for a
   "quantity" term (a rotation-matrix entry, a COM formula, a constraint row, ...) the mechanism's
   reference function fn(mech, values) -> float. It is evaluated for the physically consistent model
   (always the "consistent" variant with the checked mechanism's parameters) and for every variant
   that reproduces a named assumption of the paper.

Each term is classified:
  agrees               printed = energy = urdf (consistent model), within ``TOLERANCE``;
  paper typo           printed differs; the corrected expression agrees with the energy and the urdf
                       (the consistent model, or the variant of a named assumption);
  modelling assumption printed = energy, but energy != urdf (consistent) and the variant that
                       reproduces a named assumption of the paper agrees;
  unreadable           the paper's term cannot be read (``Term(printed=None, unreadable=...)``); its
                       reconstruction (``Correction(expr=...)``) agrees as a printed term would;
  unexplained          anything else.
Terms without an energy reference ("quantity"; Fv or Q when the paper gives no dissipation or input
power) are judged by Pinocchio alone: agrees (consistent), modelling assumption (a variant), paper
typo (the correction agrees with the consistent model or a variant).

Errors are relative to a scale per group of terms (all entries of M; all G; all C q' rows; all
energies; each quantity on its own): at each state, max(the largest magnitude of the group's
reference values (energy and urdf) at that state, the median of that over the states), so that
states where the whole group vanishes (zero velocity, upright, q = 0 for C q') compare with the
group's typical magnitude instead of dividing round-off by ~0. ``TOLERANCE`` = 1e-9 relative:
double-precision evaluation of both references agrees to ~1e-15; the smallest physical discrepancy
seen so far (the axial inertia of the rotary pendulum's rod) is ~1e-4.

The Coriolis matrix is not unique. The printed C entries are first compared with the Christoffel
form derived from the paper's energy; if the (corrected) entries all equal it, entries are compared
one by one. Otherwise the paper uses another factorization: an entry C_ij is then judged by its
row's product, sum_l C_il q'_l with the other entries of the row corrected, and the rows
``<C>qdot<i>`` themselves are compared with the references.

A mechanism supplies only data (``terms``): a ``PrintedTerms`` as ``SPEC.printed_terms``; its
coordinate map (``SPEC.coordinates``) must give ``jacobian`` and, unless it is a
``JointCoordinateMap`` (affine, so dJ/dp = 0), ``jacobian_derivatives(model, p) -> (nv, n, n)`` with
[:, :, k] = dJ/dp_k.

Modules: ``terms`` (data types), ``sampling`` (states), ``paper_model`` (sources 1, 2 and
``paper_equations``), ``pinocchio_terms`` (source 3), ``classify`` (comparisons, statuses),
``check`` (``run_check``), ``readings`` (verdict counts of a paper's readings), ``report`` (typed
results, JSON, table), ``errata`` (model card), ``plots``.
"""
from typing import TYPE_CHECKING

from .._lazy import lazy_exports

if TYPE_CHECKING:  # for type checkers and the API docs (griffe)
    from .check import MAX_STATES, run_check
    from .classify import SCALE_FLOOR, TOLERANCE, Comparisons, Error, VariantErrors, classify_term
    from .errata import errata_markdown, update_model_card
    from .paper_model import PaperModel, paper_equations
    from .pinocchio_terms import PinocchioTerms, jacobian_derivatives, urdf_terms
    from .plots import STATUS_COLORS, plot_discrepancies
    from .readings import ReadingCount, reading_counts, readings_markdown
    from .report import AssumptionSize, CoriolisForm, CrossCheckReport, EntryForm, TermResult
    from .sampling import States, sample_states
    from .terms import DEFAULT_RANGES, KINDS, STATUSES, Assumption, Correction, PrintedTerms, Reading, Term

# imported on first use (sympy, matplotlib and Pinocchio are slow to import)
_EXPORTS = {
    "MAX_STATES": ".check",
    "run_check": ".check",
    "SCALE_FLOOR": ".classify",
    "TOLERANCE": ".classify",
    "Comparisons": ".classify",
    "Error": ".classify",
    "VariantErrors": ".classify",
    "classify_term": ".classify",
    "errata_markdown": ".errata",
    "update_model_card": ".errata",
    "PaperModel": ".paper_model",
    "paper_equations": ".paper_model",
    "PinocchioTerms": ".pinocchio_terms",
    "jacobian_derivatives": ".pinocchio_terms",
    "urdf_terms": ".pinocchio_terms",
    "STATUS_COLORS": ".plots",
    "plot_discrepancies": ".plots",
    "ReadingCount": ".readings",
    "reading_counts": ".readings",
    "readings_markdown": ".readings",
    "Reading": ".terms",
    "AssumptionSize": ".report",
    "CoriolisForm": ".report",
    "CrossCheckReport": ".report",
    "EntryForm": ".report",
    "TermResult": ".report",
    "States": ".sampling",
    "sample_states": ".sampling",
    "DEFAULT_RANGES": ".terms",
    "KINDS": ".terms",
    "STATUSES": ".terms",
    "Assumption": ".terms",
    "Correction": ".terms",
    "PrintedTerms": ".terms",
    "Term": ".terms",
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = ["Assumption", "AssumptionSize", "Comparisons", "CoriolisForm", "Correction", "CrossCheckReport",
           "DEFAULT_RANGES", "EntryForm", "Error", "KINDS", "MAX_STATES", "PaperModel", "PinocchioTerms",
           "PrintedTerms", "Reading", "ReadingCount", "SCALE_FLOOR", "STATUSES", "STATUS_COLORS", "States",
           "TOLERANCE", "Term", "TermResult", "VariantErrors", "classify_term", "errata_markdown",
           "jacobian_derivatives", "paper_equations", "plot_discrepancies", "reading_counts", "readings_markdown",
           "run_check", "sample_states", "update_model_card", "urdf_terms"]
