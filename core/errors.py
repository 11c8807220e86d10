"""Errors raised by the SkyShade core (no QGIS import here)."""

NUMBA_INSTALL_HELP = (
    "SkyShade needs the Python package 'numba' in the Python that runs QGIS. Install it "
    "without replacing QGIS's NumPy:\n"
    "  Debian 12 and 13, Ubuntu: sudo apt install python3-numba  (the distribution's Numba, "
    "built for its NumPy; then restart QGIS)\n"
    "  Any system, from QGIS: Processing > Toolbox > SkyShade > Install Numba for SkyShade, or "
    "qgis_process run skyshade:installnumba  (pip puts Numba into a folder of the QGIS "
    "profile, python/skyshade-deps; no restart)\n"
    "  By hand, Windows (OSGeo4W / QGIS installer): open the OSGeo4W Shell and run  "
    "python -m pip install numba\n"
    "  By hand, macOS (QGIS.app): /Applications/QGIS.app/Contents/MacOS/bin/python3 -m pip "
    "install --user numba\n"
    "  conda: conda install -c conda-forge numba\n"
    "After apt, pip or conda by hand, restart QGIS."
)


class NumbaUnavailableError(ImportError):
    """Numba is missing or broken; the message says how to install it."""

    def __init__(self, cause=None):
        detail = f" (import failed: {cause})" if cause is not None else ""
        super().__init__(NUMBA_INSTALL_HELP + detail)
