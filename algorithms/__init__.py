"""The SkyShade Processing algorithms: the QGIS glue around ``core/``.

Parameters, messages, GDAL block I/O and feedback live here, the computing in ``core/``:
``base`` (the algorithms' base class: what every run does first), ``qgis_parameters`` (the
parameters from core/run/parameters.py's table, read and checked), ``checks`` (the DEM and the
ranges before a run), ``sources`` (the DEM read in windows), ``outputs`` (output paths
checked, rasters written tile by tile), ``plan_messages`` (core/run/planning.py's plan in QGIS's
words), ``kernels`` (Numba's kernels and threads, the run's clock), ``gdal_utils``,
``plugin_info`` (the icon and version), ``tiled`` (the tile loop of the raster algorithms,
core/run/jobs.py's tiles), one module per algorithm, ``styling`` (how outputs load) and
``compat`` (QGIS 3.22 to 4).
"""


def all_algorithms():
    from .horizon import HorizonAlgorithm
    from .installnumba import InstallNumbaAlgorithm
    from .horizonprofile import HorizonProfileAlgorithm
    from .multihillshade import MultiHillshadeAlgorithm
    from .pointshade import PointShadeAlgorithm
    from .settingsreport import SettingsReportAlgorithm

    return [HorizonAlgorithm(), MultiHillshadeAlgorithm(), PointShadeAlgorithm(),
            SettingsReportAlgorithm(), InstallNumbaAlgorithm(), HorizonProfileAlgorithm()]
