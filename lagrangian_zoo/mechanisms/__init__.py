"""One module per mechanism, each defining ``SPEC`` (a ``lagrangian_zoo.spec.MechanismSpec``).

Modules are discovered by name: dropping a new module here (and its robots/<name>/ folder) is all a
new mechanism needs.
"""
from __future__ import annotations

import importlib
import pkgutil
from functools import lru_cache

from ..errors import unknown


@lru_cache(maxsize=None)
def _specs() -> dict:
    specs = {}
    for info in pkgutil.iter_modules(__path__):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{__name__}.{info.name}")
        spec = getattr(module, "SPEC", None)
        if spec is not None:
            specs[spec.name] = spec
    return specs


def names() -> list[str]:
    return sorted(_specs())


def get(name: str):
    specs = _specs()
    if name not in specs:
        raise unknown("mechanism", name, specs)
    return specs[name]
