"""Processing provider ``skyshade``."""
import configparser
import os

from qgis.core import QgsProcessingProvider
from qgis.PyQt.QtGui import QIcon

PLUGIN_DIR = os.path.dirname(os.path.abspath(__file__))
ICON_PATH = os.path.join(PLUGIN_DIR, "icon.png")


def plugin_version():
    cfg = configparser.ConfigParser()
    cfg.read(os.path.join(PLUGIN_DIR, "metadata.txt"), encoding="utf-8")
    return cfg.get("general", "version", fallback="0")


class SkyShadeProvider(QgsProcessingProvider):
    def id(self):
        return "skyshade"

    def name(self):
        return "SkyShade"

    def longName(self):  # noqa: N802
        return f"SkyShade {plugin_version()}"

    def icon(self):
        return QIcon(ICON_PATH)

    def svgIconPath(self):  # noqa: N802
        return os.path.join(PLUGIN_DIR, "icon.svg")

    def versionInfo(self):  # noqa: N802
        return plugin_version()

    def supportedOutputRasterLayerExtensions(self):  # noqa: N802
        """Only formats the algorithms can write tile by tile (no .vrt, no CreateCopy-only
        formats such as .png): the dialog's list, and what an output may end with."""
        from .algorithms.common import writable_raster_extensions

        return writable_raster_extensions()

    def loadAlgorithms(self):  # noqa: N802
        from .algorithms import all_algorithms

        for alg in all_algorithms():
            self.addAlgorithm(alg)
