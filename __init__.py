"""SkyShade: terrain shading under uniform diffuse sky illumination (Kennelly & Stewart)."""


def classFactory(iface):  # noqa: N802 (QGIS API name)
    """QGIS entry point; ``iface`` is None under qgis_process and is never touched here."""
    from .skyshade_plugin import SkyShadePlugin

    return SkyShadePlugin(iface)
