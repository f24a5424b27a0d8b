"""PEP 562 lazy re-exports: a package names what it exports and from which submodule; the submodule
is imported on first attribute access. This keeps ``import lagrangian_zoo`` (and so the command
line's ``--help`` and ``list``) from importing Pinocchio, scipy, sympy and matplotlib up front."""
from __future__ import annotations

import importlib


def lazy_exports(package: str, exports: dict[str, str]):
    """``__getattr__`` and ``__dir__`` for ``package`` re-exporting ``{name: ".submodule"}``."""
    def __getattr__(name: str):
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(exports[name], package), name)
        globals_of(package)[name] = value  # cached: the next access is a plain global
        return value

    def __dir__():
        return sorted({*globals_of(package), *exports})

    return __getattr__, __dir__


def globals_of(package: str) -> dict:
    import sys
    return vars(sys.modules[package])
