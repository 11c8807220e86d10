"""Make the repository root importable as the package ``skyshade``.

The checkout folder may have any name (``main``, ``skyshade-1.0`` ...), so the
tests register it under the package name explicitly.  The root ``__init__.py``
(QGIS's ``classFactory``) must not import qgis at module import; if it does not
exist yet, an empty namespace-like package module is created instead.
"""
import importlib.util
import pathlib
import sys
import types

ROOT = pathlib.Path(__file__).resolve().parents[1]
PACKAGE = "skyshade"


def ensure_package():
    """Register ROOT as ``skyshade`` in sys.modules (idempotent) and return it."""
    mod = sys.modules.get(PACKAGE)
    if mod is not None:
        return mod
    init = ROOT / "__init__.py"
    if init.exists():
        spec = importlib.util.spec_from_file_location(
            PACKAGE, init, submodule_search_locations=[str(ROOT)])
        mod = importlib.util.module_from_spec(spec)
        sys.modules[PACKAGE] = mod
        try:
            spec.loader.exec_module(mod)
        except BaseException:
            del sys.modules[PACKAGE]
            raise
    else:
        mod = types.ModuleType(PACKAGE)
        mod.__path__ = [str(ROOT)]
        mod.__file__ = None
        mod.__package__ = PACKAGE
        sys.modules[PACKAGE] = mod
    return mod


ensure_package()
