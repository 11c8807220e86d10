"""Translation of the user-facing strings (names, labels, help, messages), as QGIS plugins do it.

Every such string goes through :func:`tr` at run time (inside a method or function, never at
import time), with one context, ``SkyShade``, for the whole plugin: a string keeps its
translation wherever it is called from (a base-class method, a helper in ``qgis_parameters``).  With no
translator installed ``QCoreApplication.translate`` returns the source text unchanged, so the
English messages are byte-identical.  Strings built from pieces are translated as a template
with named ``{placeholders}`` and formatted afterwards, so translators see one stable string.

Module-level lists of labels are marked with :func:`tr_noop` (``QT_TRANSLATE_NOOP``: seen by
the extractor, translated where they are used).  The catalogue is i18n/skyshade_<locale>.ts,
refreshed by ``make translations`` (scripts/update_translations.py) and compiled to .qm by
``lrelease``; skyshade_plugin.py installs the .qm of the user's locale.
"""
from qgis.PyQt.QtCore import QCoreApplication

CONTEXT = "SkyShade"


def tr(text, context=CONTEXT):
    """``text`` in the user's language (the installed translators), else ``text`` itself."""
    return QCoreApplication.translate(context, text)


def tr_noop(text, context=CONTEXT):
    """Mark ``text`` for translation without translating it (for import-time constants)."""
    return text
