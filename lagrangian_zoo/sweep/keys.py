"""What a sweep varies: ``--vary KEY=START:STOP:NUM`` parsed against a mechanism's parameters,
scenario options and paper coordinates (``Vary``, ``parse_vary``, ``resolve_key``), refused when two
keys set one quantity (``check_distinct``), and the grid or random samples of their values (``points``)."""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from ..errors import UnknownNameError, ZooError

MAX_RUNS = 1_000_000      # runs of one sweep, grid or --samples (each row's metrics are held in memory)


@dataclass(frozen=True)
class Vary:
    """One varied key: kind "param" | "option" | "p0" | "pd0", name (parameter, option or paper
    coordinate), index (of the coordinate, for p0/pd0), range and count (None with samples)."""
    key: str
    kind: str
    name: str
    index: int | None
    start: float
    stop: float
    num: int | None

    def values(self) -> np.ndarray:
        return np.linspace(self.start, self.stop, self.num)

    @property
    def canonical(self) -> str:
        """The quantity varied, whatever the spelling: param.NAME, option.NAME, p0.NAME or pd0.NAME."""
        return f"{self.kind}.{self.name}"


def _number(text, what, item):
    try:
        x = float(text)
    except ValueError:
        raise ZooError(f"--vary {item!r}: {what} {text!r} is not a number; expected KEY=START:STOP:NUM, "
                       f"e.g. --vary m3=0.03:0.05:5") from None
    if not math.isfinite(x):
        raise ZooError(f"--vary {item!r}: {what} must be finite")
    return x


def parse_vary(item: str, spec, scenario: str, samples: int | None = None) -> Vary:
    """KEY=START:STOP:NUM (NUM optional with samples) for a mechanism spec and scenario name."""
    key, sep, rng = str(item).partition("=")
    key = key.strip()
    parts = rng.split(":")
    if not sep or not key or len(parts) not in (2, 3) or any(not p.strip() for p in parts):
        raise ZooError(f"--vary {item!r}: expected KEY=START:STOP:NUM, e.g. --vary m3=0.03:0.05:5")
    start, stop = _number(parts[0], "START", item), _number(parts[1], "STOP", item)
    num = None
    if len(parts) == 3:
        try:
            num = int(parts[2])
        except ValueError:
            raise ZooError(f"--vary {item!r}: NUM {parts[2]!r} is not a whole number; it counts the values "
                           f"from START to STOP (>= 1)") from None
        if num <= 0:
            raise ZooError(f"--vary {item!r}: NUM = {num} is not allowed; it must be >= 1")
    elif samples is None:
        raise ZooError(f"--vary {item!r}: NUM is missing (KEY=START:STOP:NUM); only random sampling "
                       f"(--samples N) takes KEY=START:STOP")
    if start == stop and (num is None or num > 1):
        raise ZooError(f"--vary {item!r}: the range {start:g}:{stop:g} is empty; give START != STOP, or NUM = 1 "
                       f"for a single value")
    kind, name, index = resolve_key(spec, scenario, key)
    return Vary(key=key, kind=kind, name=name, index=index, start=start, stop=stop, num=num)


def check_distinct(spec, scenario: str, varies: list[Vary], options: dict | None = None) -> None:
    """Refuse two --vary keys for one quantity: two spellings (cv, param.cv), or a scenario option and
    the initial state or parameter it sets (tilt and p0.theta1): one would overwrite the other's
    values while the rows carried both labels."""
    seen: dict[str, str] = {}
    for v in varies:
        for quantity in (v.canonical, *_option_targets(spec, scenario, v, varies, options)):
            if quantity in seen:
                raise ZooError(f"--vary {seen[quantity]} and --vary {v.key} both set {quantity}; vary it once")
            seen[quantity] = v.key


def _option_targets(spec, scenario, v: Vary, varies, options) -> list[str]:
    """The initial states and parameters a varied scenario option sets (found by building the scenario
    at two of its values), when another key varies such a quantity; else []."""
    if v.kind != "option" or not any(w.kind in ("p0", "pd0", "param") for w in varies):
        return []
    from ..mechanism import load
    mech = load(spec)
    values = (v.start, v.stop) if v.start != v.stop else (v.start, v.start + 1.0)
    try:
        a, b = (spec.scenario(scenario, mech, **{**(options or {}), v.name: x}) for x in values)
    except ZooError:
        return []   # the values themselves are refused later, with their own message
    coords = list(spec.coordinates.names)
    out = []
    for kind, x, y in (("p0", a.p0, b.p0), ("pd0", a.pd0, b.pd0)):
        diff = np.asarray(x, dtype=float) != np.asarray(y, dtype=float)
        out += [f"{kind}.{coords[j]}" for j in np.flatnonzero(diff)]
    out += [f"param.{k}" for k in set(a.params) | set(b.params) if a.params.get(k) != b.params.get(k)]
    return out


def scenario_options(spec, scenario: str) -> list[str]:
    import inspect
    if scenario not in spec.scenarios:
        from ..errors import unknown
        raise unknown(f"scenario of {spec.name}", scenario, spec.scenarios)
    return [p for p in inspect.signature(spec.scenarios[scenario]).parameters if p != "mech"]


def resolve_key(spec, scenario: str, key: str):
    """(kind, name, index) of a --vary key, or an UnknownNameError listing what may be varied."""
    params = [p.name for p in spec.parameters]
    options = scenario_options(spec, scenario)
    coords = list(spec.coordinates.names)
    prefix, dot, rest = key.partition(".")
    if dot and prefix in ("p0", "pd0") and rest in coords:
        return prefix, rest, coords.index(rest)
    if dot and prefix == "param" and rest in params:
        return "param", rest, None
    if dot and prefix == "option" and rest in options:
        return "option", rest, None
    if not dot and key in params:
        return "param", key, None
    if not dot and key in options:
        return "option", key, None
    allowed = params + options + [f"p0.{c}" for c in coords] + [f"pd0.{c}" for c in coords]
    raise UnknownNameError(f"unknown --vary key {key!r} for {spec.name}/{scenario}; allowed: parameters "
                           f"{', '.join(params)}; scenario options {', '.join(options) or '(none)'}; initial "
                           f"states {', '.join(allowed[len(params) + len(options):])}")


def points(varies: list[Vary], samples: int | None = None, seed: int = 0) -> list[dict]:
    """The grid (Cartesian product) of the keys' values, or ``samples`` uniform random points in
    their box (reproducible with ``seed``). Each point maps key -> value."""
    if samples is not None:
        if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or not 1 <= samples <= MAX_RUNS:
            raise ZooError(f"--samples {samples!r} is not allowed; use a whole number from 1 to {MAX_RUNS:,}")
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ZooError(f"--seed {seed!r} is not allowed; use a whole number >= 0")
        rng = np.random.default_rng(seed)
        cols = [rng.uniform(min(v.start, v.stop), max(v.start, v.stop), samples) if v.start != v.stop
                else np.full(samples, v.start) for v in varies]
        return [{v.key: float(c[i]) for v, c in zip(varies, cols)} for i in range(samples)]
    total = math.prod(v.num for v in varies)
    if total > MAX_RUNS:
        raise ZooError(f"the grid has {total:,} runs, more than {MAX_RUNS:,}; use fewer values or --samples")
    return [{v.key: float(x) for v, x in zip(varies, combo)}
            for combo in itertools.product(*(v.values() for v in varies))]
