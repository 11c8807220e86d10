"""Processing provider ``skyshade``."""
from qgis.core import QgsProcessingProvider

from .algorithms import plugin_info


class SkyShadeProvider(QgsProcessingProvider):
    def id(self):
        return "skyshade"

    def name(self):
        return "SkyShade"

    def longName(self):  # noqa: N802
        return f"SkyShade {plugin_info.plugin_version()}"

    def icon(self):
        return plugin_info.icon()

    def svgIconPath(self):  # noqa: N802
        return plugin_info.SVG_ICON_PATH

    def versionInfo(self):  # noqa: N802
        return plugin_info.plugin_version()

    def supportedOutputRasterLayerExtensions(self):  # noqa: N802
        """Only formats the algorithms can write tile by tile (no .vrt, no CreateCopy-only
        formats such as .png): the dialog's list, and what an output may end with."""
        from .algorithms.gdal_utils import writable_raster_extensions

        return writable_raster_extensions()

    def loadAlgorithms(self):  # noqa: N802
        from .algorithms import all_algorithms

        for alg in all_algorithms():
            self.addAlgorithm(alg)
