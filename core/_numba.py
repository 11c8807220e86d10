"""Lazy access to Numba-compiled kernels.

Numba is imported only when a kernel is first needed, so that the plugin, its
provider and its help load in a QGIS without Numba, and the algorithm can then
fail with an actionable message instead of crashing QGIS at start-up.
"""
import importlib
import threading

from .errors import NumbaUnavailableError

_lock = threading.Lock()
_loaded = {}

# One process-wide lock: Numba's default threading layers abort the process if
# two parallel kernels are entered at once (batch mode, models).
KERNEL_LOCK = threading.RLock()


def kernels(name):
    """Import and return ``core.<name>`` (a module that imports numba)."""
    with _lock:
        mod = _loaded.get(name)
        if mod is not None:
            return mod
        try:
            mod = importlib.import_module(f"{__package__}.{name}")
        except NumbaUnavailableError:
            raise
        except Exception as exc:  # ImportError, or numba failing to initialise
            raise NumbaUnavailableError(exc) from exc
        _loaded[name] = mod
        return mod


def set_threads(n):
    """Set Numba's thread count (clamped to what Numba allows); no-op if n <= 0."""
    if not n or n <= 0:
        return
    import numba
    n = max(1, min(int(n), numba.config.NUMBA_NUM_THREADS))
    numba.set_num_threads(n)


def is_compiled(func):
    """True when a dispatcher already holds a compiled signature (cached or JIT)."""
    try:
        return bool(func.signatures)
    except AttributeError:
        return True


def damaged_cache(exc):
    """The folder of Numba's on-disk cache when ``exc`` was raised while loading a cached
    kernel (a truncated or corrupted .nbi/.nbc file: an unpickling error), else None."""
    import os

    tb = exc.__traceback__
    found = None
    while tb is not None:
        frame = tb.tb_frame
        if frame.f_code.co_filename.replace("\\", "/").endswith("numba/core/caching.py"):
            owner = frame.f_locals.get("self")
            found = getattr(owner, "_cache_path", None) or found or ""
        tb = tb.tb_next
    if found is None:
        return None
    if not found:
        import numba
        found = numba.config.CACHE_DIR or os.path.join(os.path.dirname(__file__), "__pycache__")
    return found
