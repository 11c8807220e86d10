"""GDAL's error mode for SkyShade's own GDAL calls: set around them, restored after.

Inside QGIS, GDAL's Python bindings are shared by every plugin and by QGIS's own scripts, so
SkyShade never sets the mode for the process (``gdal.UseExceptions()`` at import would change
how GDAL reports errors to all of them).  Its GDAL calls run inside :func:`raising` (a
failure raises RuntimeError, which the code expects: without it ``gdal.Open`` and
``Driver.Create`` return None and a failed read gives None) or :func:`quiet` (exceptions and
messages off, for code that reads ``gdal.GetLastErrorType()`` itself), and each restores the
mode the caller had.  Both are context managers and decorators::

    with raising() as gdal:
        ds = gdal.Open(path)

Where GDAL keeps a mode per thread (``gdal.ExceptionMgr`` over a thread-local state, GDAL
3.7 and later) only the calling thread's mode is set.  Before that GDAL has one mode for the
process: it is switched for the block, and SkyShade's blocks take turns (a lock), so that
one never switches back a mode another thread's block still needs; a block holds GDAL calls
only (never a wait for another thread).  ``scripts/`` are programs and set their own mode.
"""
import contextlib
import threading

#: the turns of the blocks that switch the process-wide mode (GDAL before 3.7)
_TURNS = threading.RLock()


def _thread_local(gdal):
    """Whether ``gdal.ExceptionMgr`` sets the calling thread's mode only."""
    return hasattr(gdal, "ExceptionMgr") and hasattr(gdal, "_SetExceptionsLocal")


def _switch(gdal, on):
    if on:
        gdal.UseExceptions()
    else:
        gdal.DontUseExceptions()


@contextlib.contextmanager
def exceptions(on):
    """GDAL's exceptions on (``on`` true) or off for the block, the previous mode restored
    after; yields ``osgeo.gdal``."""
    from osgeo import gdal
    on = bool(on)
    if _thread_local(gdal):
        with gdal.ExceptionMgr(useExceptions=on):
            yield gdal
        return
    with _TURNS:
        switched = bool(gdal.GetUseExceptions()) != on
        if switched:
            _switch(gdal, on)
        try:
            yield gdal
        finally:
            if switched:
                _switch(gdal, not on)


def raising():
    """GDAL's failures raise RuntimeError inside the block (see the module's text)."""
    return exceptions(True)


@contextlib.contextmanager
def quiet():
    """GDAL's exceptions and messages off inside the block, for code that checks what GDAL
    returns and ``gdal.GetLastErrorType()`` itself (closing a dataset whose flush failed
    would raise again in its destructor: "Exception ignored in ..."); yields ``osgeo.gdal``."""
    with exceptions(False) as gdal:
        gdal.PushErrorHandler("CPLQuietErrorHandler")
        try:
            yield gdal
        finally:
            gdal.PopErrorHandler()
