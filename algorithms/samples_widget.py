"""The dialog's choice of valid SAMPLES counts for skyshade:multihillshade.

SAMPLES stays an integer parameter, so every call that passes a count today (qgis_process
--SAMPLES=121, processing.run, saved models, batch files) keeps working and an invalid count
is still refused with the message of checkParameterValues. Only the toolbox and batch dialogs
show a drop-down of the valid counts, (m - 1)^2 for an even m (paper section 3.1, Table 1),
instead of a spin box that accepts 100 and refuses it at run time. The model designer keeps
QGIS's own widget, which can also take the value from a model input.

Loaded by Processing's widget factory from the parameter's ``widget_wrapper`` metadata (a
dotted class path, so that it survives a saved model), never at plugin start.
"""
from processing.gui.wrappers import DIALOG_BATCH, WidgetWrapper
from qgis.gui import QgsGui
from qgis.PyQt.QtWidgets import QComboBox

from ..core.sky_weights import TABLE1_COUNTS, TABLE1_SPACING_DEG, valid_counts

NOTES = dict(zip(TABLE1_COUNTS, (f"Table 1, {s} deg spacing" for s in TABLE1_SPACING_DEG)))
NOTES[121] = "Table 1, 15 deg spacing, the paper's choice (default)"


def label(n):
    return f"{n} ({NOTES[n]})" if n in NOTES else str(n)


class SamplesWidgetWrapper(WidgetWrapper):
    def __new__(cls, param, dialog, row=0, col=0, **kwargs):
        if dialog.__class__.__name__ == "ModelerParametersDialog":
            # the designer: QGIS's own widget (a value, or a model input)
            return QgsGui.processingGuiRegistry().createModelerParameterWidget(
                dialog.model, dialog.childId, param, dialog.context)
        return super().__new__(cls)

    def createWidget(self, **kwargs):  # noqa: N802
        combo = QComboBox()
        for n in valid_counts():
            combo.addItem(label(n), n)
        combo.setToolTip(self.parameterDefinition().help())
        if self.dialogType == DIALOG_BATCH:
            combo.setMinimumContentsLength(4)
        combo.currentIndexChanged.connect(lambda _i: self.widgetValueHasChanged.emit(self))
        return combo

    def setValue(self, value):  # noqa: N802
        try:
            n = int(value)
        except (TypeError, ValueError):
            return
        i = self.widget.findData(n)
        if i < 0:  # a count the list lacks (an invalid one from a batch file): shown as is
            self.widget.addItem(str(n), n)
            i = self.widget.count() - 1
        self.widget.setCurrentIndex(i)

    def value(self):
        return self.widget.currentData()
