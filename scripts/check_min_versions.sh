#!/usr/bin/env bash
# The minimum-versions check: a fresh virtual environment with every dependency at the lowest
# version pyproject.toml allows (ci/min-versions.txt, as pip constraints), then a short subset of
# the fast suite. CI (.ci/run) tests what a new user gets today; this tests the other end of the
# ranges we promise. Slow (its own venv, a kernel build): run before changing a floor, and before
# a release. Usage: scripts/check_min_versions.sh [pytest args]   (env MIN_VENV: the venv folder,
# default .venv-min, reused if present)
set -euo pipefail
cd "$(dirname "$0")/.."
VENV="${MIN_VENV:-.venv-min}"
if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
fi
. "$VENV/bin/activate"
python -m pip install --quiet --disable-pip-version-check -c ci/min-versions.txt -e . pytest pytest-xdist hypothesis mujoco
# every pin really installed (a constraint pip could not honour would have failed above; this also
# catches a dependency missing from the file)
python - <<'PY'
import re, sys, tomllib
from importlib.metadata import version
pins = dict(re.match(r"([A-Za-z0-9_.-]+)==(\S+)", line).groups()
            for line in open("ci/min-versions.txt") if line.strip() and not line.startswith("#"))
deps = tomllib.load(open("pyproject.toml", "rb"))["project"]["dependencies"]
missing = [d for d in deps if re.match(r"[A-Za-z0-9_.-]+", d).group(0) not in pins]
wrong = {k: version(k) for k, v in pins.items() if version(k) != v}
print("installed at the minimum:", ", ".join(f"{k} {v}" for k, v in pins.items()))
if missing or wrong:
    sys.exit(f"not pinned: {missing}; installed otherwise: {wrong}")
PY
export LAGRANGIAN_ZOO_CACHE="${LAGRANGIAN_ZOO_CACHE_MIN:-$PWD/$VENV/kernel-cache}"
export PYTHONPATH="$PWD"
# the subset: the physics core (plant, elements, constraints, both integrators, the compiled kernel,
# the batch engine against the reference RK4), the coordinate maps and MuJoCo's second opinion
python -m pytest -q -m "not slow" -p no:cacheprovider \
    tests/test_force_elements.py tests/test_ground_contact.py tests/test_end_stop.py tests/test_rolling.py \
    tests/test_constraints.py tests/test_coordinates.py tests/test_kernel.py tests/test_batch.py \
    tests/test_rotary_pendulum.py tests/test_mjcf.py "$@"
