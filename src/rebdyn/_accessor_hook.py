"""Register ``ds.rebdyn`` (:mod:`rebdyn.accessor`) without making ``import
rebdyn`` load xarray: at once when xarray is loaded already, else by a
one-shot import hook that imports :mod:`rebdyn.accessor` right after xarray
itself has been imported (the CLI's commands that need no xarray start
without it)."""

from __future__ import annotations

import importlib
import importlib.util
import sys

__all__ = ["install"]


class _RegisteringLoader:
    """xarray's own loader, then the accessor; everything else delegated."""

    def __init__(self, loader):
        self._loader = loader

    def __getattr__(self, name):
        return getattr(self._loader, name)

    def create_module(self, spec):
        return self._loader.create_module(spec)

    def exec_module(self, module) -> None:
        self._loader.exec_module(module)
        # xarray keeps its own loader afterwards
        module.__loader__ = self._loader
        if getattr(module, "__spec__", None) is not None:
            module.__spec__.loader = self._loader
        importlib.import_module("rebdyn.accessor")


class _XarrayFinder:
    """A meta-path finder that answers for ``xarray`` only, once."""

    def find_spec(self, name, path=None, target=None):
        if name != "xarray":
            return None
        if self in sys.meta_path:
            sys.meta_path.remove(self)
        spec = importlib.util.find_spec(name)
        if spec is not None and spec.loader is not None and hasattr(spec.loader, "exec_module"):
            spec.loader = _RegisteringLoader(spec.loader)
        return spec


def install() -> None:
    """Register the accessor now (xarray loaded) or when xarray is imported."""
    if "xarray" in sys.modules:
        importlib.import_module("rebdyn.accessor")
    elif not any(isinstance(f, _XarrayFinder) for f in sys.meta_path):
        sys.meta_path.insert(0, _XarrayFinder())
