"""The QGIS plugin object: registers the SkyShade Processing provider."""
from qgis.core import QgsApplication


class SkyShadePlugin:
    def __init__(self, iface):
        # Kept for QGIS's sake; qgis_process passes None and nothing here uses it.
        self.iface = iface
        self.provider = None

    def initProcessing(self):  # noqa: N802
        if self.provider is not None:
            return
        from .skyshade_provider import SkyShadeProvider

        self.provider = SkyShadeProvider()
        QgsApplication.processingRegistry().addProvider(self.provider)

    def initGui(self):  # noqa: N802
        self.initProcessing()

    def unload(self):
        if self.provider is not None:
            QgsApplication.processingRegistry().removeProvider(self.provider)
            self.provider = None
