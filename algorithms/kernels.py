"""A run's Numba kernels in QGIS: imported or an actionable message, on QGIS's number of
threads, a first run's compile announced; and the run's clock.
"""
import time

from qgis.core import QgsProcessingException

from ..core import numba_runtime
from ..core.errors import NumbaUnavailableError
from . import compat
from .i18n import tr


def require_kernels(name="kernels.horizon_entry", feedback=None):
    """Import the Numba kernels or raise an actionable QgsProcessingException. With a feedback,
    the install instructions go to its log once and the exception (which QGIS repeats in its
    log) is one line naming the installer."""
    try:
        return numba_runtime.kernels(name)
    except NumbaUnavailableError as exc:
        if feedback is None:
            raise QgsProcessingException(str(exc)) from exc
        feedback.pushInfo(str(exc))
        from .installnumba import numba_missing_hint
        raise QgsProcessingException(tr(
            "SkyShade needs Numba, which does not import here ({cause}): {hint}. How to "
            "install it elsewhere: above.").format(cause=exc.__cause__, hint=numba_missing_hint())
        ) from exc


def configure_threads(context, feedback):
    n = compat.context_max_threads(context)
    if n > 0:
        numba_runtime.set_threads(n)


class Stopwatch:
    """A run's clock: ``str()`` is the seconds since it started ("1.23 s")."""

    def __init__(self):
        self.t0 = time.perf_counter()

    def __str__(self):
        return f"{time.perf_counter() - self.t0:.2f} s"


def announce_compile(feedback, kernel_module):
    """Say so when the kernels are not yet loaded in this process (first run compiles)."""
    if not numba_runtime.is_compiled(kernel_module.near_field):  # every horizon run calls it
        feedback.pushInfo(tr("First run in this QGIS session: loading the Numba kernels "
                             "(from Numba's cache; compiled where it has none, on the first "
                             "run only)."))


def say_compiling(feedback):
    """Progress text (which the log shows too) when Numba begins compiling (an empty cache:
    the first run)."""
    feedback.setProgressText(tr("Numba kernels: compiling, first run only…"))
