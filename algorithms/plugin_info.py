"""The plugin's own icon (icon.png, icon.svg) and version (metadata.txt), in its folder: what
the provider (skyshade_provider.py) and every algorithm show.  Nothing here imports the
provider or an algorithm, so that both can take them from here."""
import configparser
import os

from qgis.PyQt.QtGui import QIcon

PLUGIN_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ICON_PATH = os.path.join(PLUGIN_DIR, "icon.png")
SVG_ICON_PATH = os.path.join(PLUGIN_DIR, "icon.svg")


def plugin_version():
    """metadata.txt's version ("0" where it has none)."""
    cfg = configparser.ConfigParser()
    cfg.read(os.path.join(PLUGIN_DIR, "metadata.txt"), encoding="utf-8")
    return cfg.get("general", "version", fallback="0")


def icon():
    """The plugin's icon, as the toolbox shows it beside the provider and each algorithm."""
    return QIcon(ICON_PATH)
