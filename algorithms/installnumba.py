"""Install Numba for SkyShade (``skyshade:installnumba``): Numba and llvmlite into a folder of
the QGIS profile (``<profile>/python/skyshade-deps``), never touching QGIS's NumPy
(core/numba_install.py does the work). The plugin puts that folder on sys.path when it loads,
so the other algorithms find Numba there, in the desktop and in qgis_process; the desktop's
message bar offers this algorithm when Numba is missing, and so does every algorithm's error.
"""
import os

from qgis.core import (QgsApplication, QgsProcessingAlgorithm, QgsProcessingException,
                       QgsProcessingOutputFolder, QgsProcessingOutputString)

from ..core import numba_install
from . import plugin_info
from .i18n import CONTEXT, tr

ALGORITHM_ID = "skyshade:installnumba"
FOLDER = "FOLDER"
NUMBA_VERSION = "NUMBA_VERSION"


def deps_folder():
    """``<QGIS profile>/python/skyshade-deps``: SkyShade's own folder of Python packages."""
    return os.path.join(QgsApplication.qgisSettingsDirPath(), "python",
                        numba_install.FOLDER_NAME)


def numba_missing_hint():
    """One line: how to get Numba here (the distribution's package first, where it has one)."""
    apt = numba_install.distribution_package()
    run = tr("run Processing > Toolbox > SkyShade > Install Numba for SkyShade (or "
             "qgis_process run {id}; or processing.run(\"{id}\", {{}}))").format(id=ALGORITHM_ID)
    if apt:
        return tr("{apt} and restart QGIS; or {run}").format(apt=apt, run=run)
    return run


def import_numba():
    """The numba module, or None where it does not import."""
    try:
        import numba
        return numba
    except Exception:  # noqa: BLE001 (missing, or broken: either way not usable)
        return None


class InstallNumbaAlgorithm(QgsProcessingAlgorithm):
    def tr(self, string, context=""):
        return tr(string, context or CONTEXT)

    def name(self):
        return "installnumba"

    def displayName(self):  # noqa: N802
        return self.tr("Install Numba for SkyShade")

    def group(self):
        return self.tr("Setup")

    def groupId(self):  # noqa: N802
        return "setup"

    def tags(self):
        english = ["numba", "install", "setup", "dependencies", "pip"]
        return english + [t for t in self.tr("numba,install,setup,dependencies,pip").split(",")
                          if t and t not in english]

    def shortDescription(self):  # noqa: N802
        return self.tr("Installs Numba, which SkyShade's algorithms need, into a folder of the "
                       "QGIS profile, leaving QGIS's NumPy as it is.")

    def shortHelpString(self):  # noqa: N802
        return self.tr(
            "SkyShade's algorithms run on Numba. Where the Python that runs QGIS has none, this "
            "installs Numba and llvmlite (nothing else) with pip into a folder of its own in the "
            "QGIS profile, python/skyshade-deps, which SkyShade puts on Python's path when it "
            "loads: QGIS's NumPy is never replaced, and the Numba release is the newest built "
            "for the NumPy QGIS runs. It needs pip in QGIS's Python and a connection to PyPI. "
            "<p>On Debian and Ubuntu, prefer the distribution's package: sudo apt install "
            "python3-numba. Where Numba already imports, nothing is installed.</p>"
            "<p>From the command line: qgis_process run skyshade:installnumba</p>")

    def icon(self):
        return plugin_info.icon()

    def helpUrl(self):  # noqa: N802
        from qgis.PyQt.QtCore import QUrl
        here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        return QUrl.fromLocalFile(os.path.join(here, "help", "index.html")).toString()

    def createInstance(self):  # noqa: N802
        return type(self)()

    def initAlgorithm(self, config=None):  # noqa: N802
        self.addOutput(QgsProcessingOutputFolder(FOLDER, self.tr("Folder Numba is in")))
        self.addOutput(QgsProcessingOutputString(NUMBA_VERSION, self.tr("Numba version")))

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        numba = import_numba()
        if numba is not None:
            feedback.pushInfo(self.tr("Numba {version} already imports (from {path}); nothing "
                                      "to install.").format(
                version=numba.__version__, path=os.path.dirname(numba.__file__)))
            return {FOLDER: os.path.dirname(os.path.dirname(numba.__file__)),
                    NUMBA_VERSION: numba.__version__}
        folder = deps_folder()
        apt = numba_install.distribution_package()
        if apt:
            feedback.pushInfo(self.tr("This system packages Numba for its NumPy ({apt}); "
                                      "installing with pip into {folder} instead.").format(
                apt=apt, folder=folder))
        try:
            versions = numba_install.install_numba(folder, log=feedback.pushCommandInfo)
        except (numba_install.NumbaInstallError, OSError) as exc:
            raise QgsProcessingException(self.tr(
                "Numba could not be installed into {folder}: {exc}. Install it by hand "
                "(README, Installing into QGIS desktop){apt}.").format(
                folder=folder, exc=exc,
                apt=self.tr("; here: {apt}").format(apt=apt) if apt else "")) from exc
        numba = import_numba()
        if numba is None:
            raise QgsProcessingException(self.tr(
                "Numba {version} was installed into {folder} but does not import; remove "
                "the folder and install it by hand (README, Installing into QGIS "
                "desktop).").format(version=versions["numba"], folder=folder))
        feedback.pushInfo(self.tr("Numba {version} (llvmlite {llvmlite}) installed into "
                                  "{folder}; SkyShade's algorithms can run now.").format(
            version=numba.__version__, llvmlite=versions["llvmlite"], folder=folder))
        return {FOLDER: folder, NUMBA_VERSION: numba.__version__}
