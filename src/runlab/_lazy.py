"""Lazy package exports: ``from runlab.slip import deadbeat_step`` imports only what it needs.

A package ``__init__`` declares ``name -> submodule`` and gets a module ``__getattr__``
(PEP 562) that imports the submodule on first use. ``runlab --help`` then reads the
parameter schemas without importing numba, SciPy or Pinocchio.

Where an export has its submodule's name (``runlab.biped.run`` the function, in
``runlab/biped/run.py``), the import system would bind the package attribute to the
submodule once it is imported; the package refuses that binding, so the attribute stays the
exported object, as with an eager ``from .run import run``.
"""

from __future__ import annotations

import importlib
import sys
import types
from collections.abc import Callable
from typing import Any


class _Package(types.ModuleType):
    """A package module whose exported names are never rebound to submodules."""

    def __setattr__(self, name: str, value: Any) -> None:
        if isinstance(value, types.ModuleType) and name in self.__dict__.get("_EXPORTS", {}):
            return
        super().__setattr__(name, value)


def lazy_exports(package: str,
                 exports: dict[str, str]) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``(__getattr__, __dir__)`` for ``package`` exporting ``name`` from ``exports[name]``."""
    mod = sys.modules[package]
    mod.__class__ = _Package

    def __getattr__(name: str) -> Any:  # noqa: N807 (the PEP 562 hook)
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(exports[name]), name)
        mod.__dict__[name] = value  # later lookups skip __getattr__
        return value

    def __dir__() -> list[str]:  # noqa: N807
        return sorted(set(exports) | set(mod.__dict__))

    return __getattr__, __dir__
