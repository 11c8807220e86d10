"""QgsProcessingFeedback test doubles shared by the tests."""
import time

from qgis.core import QgsProcessingFeedback


class LogFeedback(QgsProcessingFeedback):
    """Collects info and warnings."""

    def __init__(self):
        super().__init__()
        self.lines = []

    def pushInfo(self, info):  # noqa: N802
        self.lines.append(info)

    def pushWarning(self, warning):  # noqa: N802
        self.lines.append("WARNING " + warning)

    @property
    def text(self):
        return "\n".join(self.lines)


class CancelAt(QgsProcessingFeedback):
    """Cancels once progress reaches ``at`` percent and notes when."""

    def __init__(self, at):
        super().__init__()
        self.at = at
        self.cancelled_at = None
        self.progressChanged.connect(self._progress)

    def _progress(self, value):
        if value >= self.at and self.cancelled_at is None:
            self.cancelled_at = time.perf_counter()
            self.cancel()
