"""The base class of the SkyShade algorithms: group, icon, help page, and what every run
does first (GDAL's block cache, the Numba kernels and threads, the DEM opened), then the
algorithm's :meth:`~SkyShadeAlgorithm.process_dem`; the checks before a run.
"""
import os

from qgis.core import (
    QgsProcessingAlgorithm,
    QgsProcessingException,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterRasterDestination,
)
from qgis.PyQt.QtCore import QUrl

from ..core import numba_runtime
from ..core.run.outputs import UNFINISHED
from . import plugin_info
from .checks import check_dem_parameters, parameter_range_problem
from .gdal_utils import bounded_gdal_cache
from .i18n import CONTEXT, tr
from .kernels import announce_compile, configure_threads, require_kernels, say_compiling
from .outputs import check_output_path
from .sources import DemSource


class SkyShadeAlgorithm(QgsProcessingAlgorithm):
    """Common base: group, icon, help URL, and flags."""

    def tr(self, string, context=""):
        """``string`` translated, as QGIS's own Python algorithms do it (``self.tr``); the
        context defaults to the plugin's one (:data:`i18n.CONTEXT`), so a string keeps its
        translation whichever subclass or helper calls it."""
        return tr(string, context or CONTEXT)

    def search_tags(self, tags):
        """The comma-separated ``tags`` in English (what the help and most searches use)
        followed by their translation's, as QGIS's own algorithms translate theirs."""
        english = tags.split(",")
        return english + [t for t in self.tr(tags).split(",") if t and t not in english]

    def group(self):
        return self.tr("Terrain shading")

    def groupId(self):  # noqa: N802
        return "terrainshading"

    def icon(self):
        return plugin_info.icon()

    def helpUrl(self):  # noqa: N802
        """The algorithm's page in help/ (figures, parameters, units), as a file:// URL."""
        here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        page = os.path.join(here, "help", f"{self.name()}.html")
        if not os.path.exists(page):
            page = os.path.join(here, "help", "index.html")
        # QUrl builds file:///C:/... on Windows, where "file://" + path would not be a URL
        return QUrl.fromLocalFile(page).toString()

    def createInstance(self):  # noqa: N802
        return type(self)()

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        """What every SkyShade run does first, then :meth:`process_dem` with the opened DEM."""
        with bounded_gdal_cache():
            kernels = require_kernels(feedback=feedback)
            configure_threads(context, feedback)
            announce_compile(feedback, kernels)
            with numba_runtime.CompileWatch(lambda: say_compiling(feedback)) as watch:
                src = DemSource(self, parameters, context, feedback)
                try:
                    outputs = self.process_dem(src, parameters, context, feedback)
                except BaseException as exc:
                    # outputs the failing run had not closed: their temporary files go
                    UNFINISHED.discard_all(owner=src)
                    folder = numba_runtime.damaged_cache(exc) if isinstance(exc, Exception) else None
                    if folder is not None:
                        raise QgsProcessingException(
                            tr("Numba's cache of the compiled SkyShade kernels is damaged "
                               "({exc!r}). Delete the folder '{folder}' (or the files in it) "
                               "and run again: the kernels are then compiled afresh (once)."
                               ).format(exc=exc, folder=folder)) from exc
                    raise
            if watch.compiled:
                feedback.pushInfo(tr("Numba kernels: compiling, first run only, took "
                                     "{seconds:.1f} s (they are cached: later runs do not "
                                     "compile).").format(seconds=watch.seconds))
            return outputs

    def process_dem(self, src, parameters, context, feedback):
        raise NotImplementedError

    def read_settings(self, parameters, context):
        """The run's parameters, each checked by its one rule (a QgsProcessingException
        naming it); :meth:`checkParameterValues` calls it too, so a bad value is refused
        before the run starts and the run reads what was checked."""
        return None

    def checkParameterValues(self, parameters, context):  # noqa: N802
        """The DEM, :meth:`read_settings`, the output paths, then every number and choice
        within its range, with a message that names the parameter, the value and the range
        (QGIS's own check only says "Incorrect parameter value for NAME")."""
        ok, msg = check_dem_parameters(self, parameters, context)
        if not ok:
            return ok, msg
        try:
            self.read_settings(parameters, context)
        except QgsProcessingException as exc:
            return False, str(exc)
        for d in self.destinationParameterDefinitions():
            # every raster and file output (OUTPUT_HTML too): folders, formats, and no
            # output on an input or on another output, before anything is computed
            if isinstance(d, (QgsProcessingParameterRasterDestination,
                              QgsProcessingParameterFileDestination)):
                ok, msg = check_output_path(self, parameters, context, d.name())
                if not ok:
                    return ok, msg
        problem = parameter_range_problem(self, parameters, context)
        if problem:
            return False, problem
        return super().checkParameterValues(parameters, context)
