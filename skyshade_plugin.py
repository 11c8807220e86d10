"""The plugin object: installs the translation of the user's locale and registers the
SkyShade Processing provider."""
import os

from qgis.core import QgsApplication
from qgis.PyQt.QtCore import QCoreApplication, QLocale, QSettings, QTranslator

I18N_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "i18n")


def user_locale():
    """QGIS's user locale ('locale/userLocale', e.g. "de" or "pt_BR"), else the system's."""
    value = QSettings().value("locale/userLocale", "")
    return str(value) if value else QLocale.system().name()


def load_translator(locale=None, folder=I18N_DIR):
    """Install i18n/skyshade_<locale>.qm (or the language's, "pt" for "pt_BR") where it exists
    and an application does; return the QTranslator, or None."""
    app = QCoreApplication.instance()
    locale = user_locale() if locale is None else locale
    if app is None or not locale:
        return None
    for name in dict.fromkeys((locale, locale.split("_")[0][:2])):
        path = os.path.join(folder, f"skyshade_{name}.qm")
        if os.path.isfile(path):
            translator = QTranslator()
            if translator.load(path):
                QCoreApplication.installTranslator(translator)
                return translator
    return None


class SkyShadePlugin:
    def __init__(self, iface):
        # Kept for QGIS's sake; qgis_process passes None and nothing here uses it.
        self.iface = iface
        self.provider = None
        # before any algorithm is created: names, labels and help are translated at creation
        self.translator = load_translator()
        # Numba installed by skyshade:installnumba lives in the profile's own folder
        from .algorithms.installnumba import deps_folder
        from .core.numba_install import add_to_path
        add_to_path(deps_folder())
        self.numba_message = None

    def initProcessing(self):  # noqa: N802
        if self.provider is not None:
            return
        from .skyshade_provider import SkyShadeProvider

        self.provider = SkyShadeProvider()
        QgsApplication.processingRegistry().addProvider(self.provider)

    def initGui(self):  # noqa: N802
        self.initProcessing()
        self.offer_numba()

    def offer_numba(self):
        """Desktop only: where Numba does not import, a message bar offers to install it."""
        from .algorithms.installnumba import ALGORITHM_ID, import_numba, numba_missing_hint
        from .algorithms.i18n import tr

        if self.iface is None or import_numba() is not None:
            return None
        from qgis.core import Qgis
        from qgis.PyQt.QtWidgets import QPushButton

        bar = self.iface.messageBar()
        item = bar.createMessage(
            "SkyShade", tr("needs Numba, which the Python running QGIS lacks: {hint}.").format(
                hint=numba_missing_hint()))
        button = QPushButton(tr("Install Numba"))

        def install():
            import processing
            processing.execAlgorithmDialog(ALGORITHM_ID, {})
            if import_numba() is not None:
                bar.popWidget(item)

        button.clicked.connect(install)
        item.layout().addWidget(button)
        bar.pushWidget(item, Qgis.MessageLevel.Warning)
        self.numba_message = item
        return item

    def unload(self):
        if self.provider is not None:
            QgsApplication.processingRegistry().removeProvider(self.provider)
            self.provider = None
        if self.translator is not None:
            QCoreApplication.removeTranslator(self.translator)
            self.translator = None
