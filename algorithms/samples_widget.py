"""The dialog's choice of valid SAMPLES counts for skyshade:multihillshade.

SAMPLES stays an integer parameter, so every call that passes a count today (qgis_process
--SAMPLES=121, processing.run, saved models, batch files) keeps working and an invalid count
is still refused with the message of checkParameterValues. Only the toolbox and batch dialogs
show a drop-down of the valid counts, (m - 1)^2 for an even m (paper section 3.1, Table 1),
instead of a spin box that accepts 100 and refuses it at run time. The model designer keeps
QGIS's own widget, which can also take the value from a model input.

A QgsAbstractProcessingParameterWidgetWrapper (public qgis.gui API), named by the parameter's
``widget_wrapper`` metadata as a dotted class path (which survives a saved model); QGIS's
dialogs construct it as ``SamplesWidgetWrapper(parameter, dialog, row, column)``.
"""
from qgis.gui import QgsAbstractProcessingParameterWidgetWrapper, QgsGui, QgsProcessingGui
from qgis.PyQt.QtWidgets import QComboBox

from ..core.sky.sky_weights import TABLE1_COUNTS, TABLE1_SPACING_DEG, valid_counts
from .i18n import tr

#: the Table 1 spacing (degrees) of each count that has one
SPACING = dict(zip(TABLE1_COUNTS, TABLE1_SPACING_DEG))
#: the paper's own choice, labelled as such
PAPER_CHOICE = 121

_TYPES = getattr(QgsProcessingGui, "WidgetType", QgsProcessingGui)  # scoped on newer builds
_DIALOG_TYPES = {"AlgorithmDialog": _TYPES.Standard, "BatchAlgorithmDialog": _TYPES.Batch}


def note(n):
    """What the dialog says about count ``n`` beside it (its Table 1 row), or None."""
    if n == PAPER_CHOICE and n in SPACING:
        return tr("Table 1, {spacing:g} deg spacing, the paper's choice (default)").format(
            spacing=SPACING[n])
    if n in SPACING:
        return tr("Table 1, {spacing} deg spacing").format(spacing=SPACING[n])
    return None


def label(n):
    text = note(n)
    return tr("{count} ({note})").format(count=n, note=text) if text else str(n)


class SamplesWidgetWrapper(QgsAbstractProcessingParameterWidgetWrapper):
    def __new__(cls, param, dialog=None, row=0, col=0, **kwargs):
        if dialog is not None and dialog.__class__.__name__ == "ModelerParametersDialog":
            # the designer: QGIS's own widget (a value, or a model input)
            return QgsGui.processingGuiRegistry().createModelerParameterWidget(
                dialog.model, dialog.childId, param, dialog.context)
        return super().__new__(cls)

    def __init__(self, param, dialog=None, row=0, col=0, **kwargs):
        kind = _DIALOG_TYPES.get(dialog.__class__.__name__, _TYPES.Standard)
        super().__init__(param, kind)
        if dialog is not None:
            self.setDialog(dialog)

    def createWidget(self):  # noqa: N802
        combo = QComboBox()
        for n in valid_counts():
            combo.addItem(label(n), n)
        combo.setToolTip(self.parameterDefinition().toolTip())
        default = self.parameterDefinition().defaultValue()
        if default is not None:
            combo.setCurrentIndex(max(0, combo.findData(int(default))))
        combo.currentIndexChanged.connect(lambda _i: self.widgetValueHasChanged.emit(self))
        return combo

    def setWidgetValue(self, value, context):  # noqa: N802
        combo = self.wrappedWidget()
        if combo is None:
            return
        try:
            n = int(value)
        except (TypeError, ValueError):
            return
        i = combo.findData(n)
        if i < 0:  # a count the list lacks (an invalid one from a batch file): shown as is
            combo.addItem(str(n), n)
            i = combo.count() - 1
        combo.setCurrentIndex(i)

    def widgetValue(self):  # noqa: N802
        combo = self.wrappedWidget()
        return None if combo is None else combo.currentData()
