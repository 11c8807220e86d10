"""The SkyShade Processing algorithms."""


def all_algorithms():
    from .horizon import HorizonAlgorithm
    from .multihillshade import MultiHillshadeAlgorithm
    from .pointshade import PointShadeAlgorithm
    from .settingsreport import SettingsReportAlgorithm

    return [HorizonAlgorithm(), MultiHillshadeAlgorithm(), PointShadeAlgorithm(),
            SettingsReportAlgorithm()]
