"""SkyShade: terrain shading under uniform diffuse sky illumination (Kennelly & Stewart).

In QGIS this folder is the plugin (``classFactory``).  Installed with ``pip install .`` it is
the package ``skyshade``: ``skyshade.horizon(z, cell_size=1.0)``, ``skyshade.horizon_file(...)``
and the others of :mod:`skyshade.core.run.api`, loaded on first use (importing the package imports
neither qgis nor numba), and the ``skyshade`` command (:mod:`skyshade.cli`).
"""

_API = ("horizon", "multihillshade", "pointshade", "horizon_file", "multihillshade_file",
        "pointshade_file", "HorizonResult", "InputProblem", "grid_for")


def __getattr__(name):
    """The Python API's names, imported when first asked for (PEP 562)."""
    if name in _API:
        from .core.run import api
        return getattr(api, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + list(_API))


def classFactory(iface):  # noqa: N802 (QGIS API name)
    """QGIS entry point; ``iface`` is None under qgis_process and is never touched here."""
    from .skyshade_plugin import SkyShadePlugin

    return SkyShadePlugin(iface)
