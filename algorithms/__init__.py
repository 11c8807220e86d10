"""The SkyShade Processing algorithms: the QGIS glue around ``core/``.

Parameters, messages, GDAL block I/O and feedback live here, the computing in ``core/``:
``common`` (shared parameters, the DEM source, the output raster, checks), ``tiled`` (the
tile loop of the raster algorithms), one module per algorithm, ``styling`` (how outputs
load) and ``compat`` (QGIS 3.22 to 4).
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
