"""Errors raised by the SkyShade core (no QGIS import here)."""

NUMBA_INSTALL_HELP = (
    "SkyShade needs the Python package 'numba' in the Python that runs QGIS. "
    "Install it without replacing QGIS's NumPy:\n"
    "  Windows (OSGeo4W / QGIS installer): open the OSGeo4W Shell and run  "
    "python -m pip install numba\n"
    "  macOS (QGIS.app): /Applications/QGIS.app/Contents/MacOS/bin/python3 -m pip install --user numba\n"
    "  Debian/Ubuntu: sudo apt install python3-numba  (or: python3 -m pip install --user numba "
    "\"numpy==$(python3 -c 'import numpy; print(numpy.__version__)')\")\n"
    "  conda: conda install -c conda-forge numba\n"
    "then restart QGIS."
)


class NumbaUnavailableError(ImportError):
    """Numba is missing or broken; the message says how to install it."""

    def __init__(self, cause=None):
        detail = f" (import failed: {cause})" if cause is not None else ""
        super().__init__(NUMBA_INSTALL_HELP + detail)
