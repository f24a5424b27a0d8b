"""Text output a newcomer reads (issue 22): `--help` and `list` do not import the heavy machinery,
`list` aligns its columns and prints numbers to 6 significant digits, `ik` gives units, `linearize`
prints A and B, `check` reports its progress on stderr, `--variant` help lists real variants.

References: the specs' own parameter values and variants, Pinocchio's mass matrix for B, and
math.degrees for the angles; no timing is asserted (the imports are checked instead).
"""
import json
import math
import re
import subprocess
import sys

import numpy as np
import pinocchio as pin
import pytest

import lagrangian_zoo as lz
from lagrangian_zoo.cli import main
from lagrangian_zoo.mechanisms import get, names

HEAVY = ("pinocchio", "scipy", "sympy", "matplotlib")


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def _imported_after(code: str) -> list[str]:
    probe = f"import sys\n{code}\nprint([m for m in {HEAVY!r} if m in sys.modules])"
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    return eval(out.stdout.strip().splitlines()[-1])


def test_help_imports_nothing_heavy():
    """`lagrangian-zoo --help` builds every subcommand's parser without Pinocchio, scipy, sympy or
    matplotlib (they took 1.4 s of its 3 s)."""
    assert _imported_after("import lagrangian_zoo\nfrom lagrangian_zoo.cli import build_parser\n"
                           "build_parser().format_help()") == []


def test_list_imports_no_scipy_sympy_matplotlib():
    left = _imported_after("import contextlib, io\nfrom lagrangian_zoo.cli import main\n"
                           "with contextlib.redirect_stdout(io.StringIO()): main(['list'])")
    assert not set(left) & {"scipy", "sympy", "matplotlib"}, left


def test_variant_help_lists_each_mechanisms_variants(capsys):
    with pytest.raises(SystemExit):
        main(["simulate", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for name in names():
        assert f"{name}: {', '.join(get(name).variants)}" in text, name


@pytest.mark.parametrize("name", names())
def test_list_parameter_table(capsys, name):
    code, out, _ = run(capsys, "list", name)
    assert code == 0
    lines = out.splitlines()
    header = next(i for i, ln in enumerate(lines) if ln.startswith("parameter "))
    unit_col = lines[header].index("unit")
    spec = get(name)
    defaults = spec.resolve({})
    rows = lines[header + 1:header + 1 + len(spec.parameters)]
    for p, row in zip(spec.parameters, rows):
        assert row.split()[0] == p.name
        assert row[unit_col:].startswith(p.unit), (row, p.unit)   # the unit column lines up
        shown = row.split()[1]
        digits = re.sub(r"e[+-]?\d+$", "", shown).replace("-", "").replace(".", "").lstrip("0")
        assert len(digits) <= 6, shown                              # 6 significant digits at most
        assert math.isclose(float(shown), defaults[p.name], rel_tol=5e-6, abs_tol=1e-300), (shown, defaults[p.name])
        assert ("(derived)" in row) == callable(p.default)
    for line in (ln for ln in lines if ln.strip().startswith("options:")):  # no 0.37907324364723466
        for number in re.findall(r"-?\d+\.\d+(?:e[+-]?\d+)?", line):
            mantissa = re.sub(r"e[+-]?\d+$", "", number).replace("-", "").replace(".", "").lstrip("0")
            assert len(mantissa) <= 6, (number, line)


def test_ik_prints_units(capsys):
    code, out, _ = run(capsys, "ik", "walking_leg", "--target", "0.1,0.05,0.25", "--branch",
                       "shoulder=+,knee=+,foot=+")
    assert code == 0
    found = re.findall(r"(\w+) = (-?[\d.e+-]+) rad \((-?[\d.e+-]+) deg\)", out)
    assert len(found) >= 8  # 4 joints and 4 paper coordinates
    for _, rad, deg in found:
        assert math.isclose(math.degrees(float(rad)), float(deg), rel_tol=1e-5, abs_tol=1e-4)


def test_linearize_prints_A_and_B(capsys):
    """B's velocity rows are M(q_eq)^-1 times the input matrix (from Pinocchio's CRBA here); the
    position rows of A are [0 I] (dq' = v) and of B zero."""
    code, out, _ = run(capsys, "linearize", "rotary_pendulum", "--at", "upright", "--json")
    assert code == 0
    r = json.loads(out)
    A, B = np.array(r["A"]), np.array(r["B"])
    mech = lz.load("rotary_pendulum")
    nv = mech.model.nv
    assert A.shape == (2 * nv, 2 * nv) and B.shape == (2 * nv, len(mech.spec.actuated))
    assert len(r["state"]) == 2 * nv and r["inputs"] == list(mech.spec.actuated)
    np.testing.assert_array_equal(A[:nv], np.hstack([np.zeros((nv, nv)), np.eye(nv)]))
    np.testing.assert_array_equal(B[:nv], 0.0)
    from lagrangian_zoo.control import linearize_mechanism
    q_eq = linearize_mechanism(mech, "upright").q_eq
    M = pin.crba(mech.model, mech.data, q_eq)
    M = np.triu(M) + np.triu(M, 1).T
    expected = np.linalg.solve(M, mech.input_matrix())
    np.testing.assert_allclose(B[nv:], expected, rtol=1e-9, atol=1e-9 * np.abs(expected).max())
    code, text, _ = run(capsys, "linearize", "rotary_pendulum", "--at", "upright")
    assert "  A [" in text and "  B [" in text
    assert f"{B[nv, 0]:.4g}" in text  # a B entry as printed


@pytest.mark.slow
def test_check_reports_progress_on_stderr(capsys):
    code, out, err = run(capsys, "check", "rotary_pendulum", "--states", "3", "--progress")  # stderr: no tty here
    stages = [ln for ln in err.splitlines() if ln.startswith("check rotary_pendulum:")]
    assert len(stages) >= 5 and any("sympy" in s for s in stages), err
    assert "check rotary_pendulum:" not in out  # stdout stays the report
