"""Lazy access to Numba-compiled kernels.

Numba is imported only when a kernel is first needed, so that the plugin, its
provider and its help load in a QGIS without Numba, and the algorithm can then
fail with an actionable message instead of crashing QGIS at start-up.
"""
import importlib
import threading

import numpy as np

from .errors import NumbaUnavailableError

_lock = threading.Lock()
_loaded = {}

# What the log and the progress text say while, and after, Numba compiles a kernel (once:
# later runs read it from Numba's cache).
COMPILING = "compiling, first run only"

# One process-wide lock: Numba's default threading layers abort the process if
# two parallel kernels are entered at once (batch mode, models).
KERNEL_LOCK = threading.RLock()


def kernels(name):
    """Import and return ``core.<name>`` (a module that imports numba)."""
    with _lock:
        mod = _loaded.get(name)
        if mod is not None:
            return mod
        if not _loaded:
            key_cache_dir()
        try:
            mod = importlib.import_module(f"{__package__}.{name}")
        except NumbaUnavailableError:
            raise
        except Exception as exc:  # ImportError, or numba failing to initialise
            raise NumbaUnavailableError(exc) from exc
        _loaded[name] = mod
        _CLOCK.install()
        return mod


class _CompileClock:
    """Seconds Numba has spent compiling in this process (its "numba:compile" events; a
    kernel read from the cache sends none), and who wants to hear that a compile begins."""

    def __init__(self):
        self.seconds = 0.0
        self.depth = 0
        self.started = 0.0
        self.watchers = []
        self.installed = False

    def install(self):
        if self.installed:
            return
        from numba.core import event

        clock = self

        class Listener(event.Listener):
            def on_start(self, ev):
                clock.begin()

            def on_end(self, ev):
                clock.end()

        event.register("numba:compile", Listener())
        self.installed = True

    def begin(self):
        import time
        self.depth += 1
        if self.depth == 1:   # a kernel, not one that it calls (compiled inside it)
            self.started = time.perf_counter()
            for w in list(self.watchers):
                w.begun()

    def end(self):
        import time
        self.depth -= 1
        if self.depth == 0:
            self.seconds += time.perf_counter() - self.started


_CLOCK = _CompileClock()


def compile_seconds():
    """Seconds Numba has spent compiling SkyShade's (or any) kernels in this process so far."""
    return _CLOCK.seconds


class CompileWatch:
    """``with CompileWatch(on_start) as w:`` ... ``w.seconds``: the seconds Numba compiled
    inside the block; ``on_start()`` is called when the first compile in it begins (a
    first run, with an empty cache), to say why the run waits."""

    def __init__(self, on_start=None):
        self.on_start = on_start
        self.seconds = 0.0
        self.compiled = False
        self._from = 0.0

    def begun(self):
        if not self.compiled:
            self.compiled = True
            if self.on_start is not None:
                self.on_start()

    def __enter__(self):
        import sys
        if "numba" in sys.modules:   # else kernels() installs the clock when it imports numba
            _CLOCK.install()
        self._from = _CLOCK.seconds
        _CLOCK.watchers.append(self)
        return self

    def __exit__(self, *exc):
        _CLOCK.watchers.remove(self)
        self.seconds = _CLOCK.seconds - self._from
        return False


def compile_note(seconds):
    """The log's line after a run that compiled kernels for ``seconds``."""
    return (f"Numba kernels: {COMPILING}, took {seconds:.1f} s (they are cached: later runs "
            "do not compile).")


def chunk_count():
    """How many pieces a parallel kernel's lines are cut into: 8 per Numba thread (a thread
    that finishes early takes another)."""
    import numba
    return 8 * numba.get_num_threads()


def set_threads(n):
    """Set Numba's thread count (clamped to what Numba allows); no-op if n <= 0."""
    if not n or n <= 0:
        return
    import numba
    n = max(1, min(int(n), numba.config.NUMBA_NUM_THREADS))
    numba.set_num_threads(n)


def _layout_free(ty):
    """``ty`` with every array of two or more dimensions (also inside named tuples and
    tuples) typed as layout 'A' (any strides)."""
    from numba.core import types
    if isinstance(ty, types.Array):
        return ty.copy(layout="A") if ty.ndim >= 2 and ty.layout != "A" else ty
    if isinstance(ty, types.NamedUniTuple):
        return types.NamedUniTuple(_layout_free(ty.dtype), ty.count, ty.instance_class)
    if isinstance(ty, types.NamedTuple):
        return types.NamedTuple([_layout_free(t) for t in ty.types], ty.instance_class)
    if isinstance(ty, types.UniTuple):
        return types.UniTuple(_layout_free(ty.dtype), ty.count)
    if isinstance(ty, types.Tuple):
        return types.Tuple([_layout_free(t) for t in ty.types])
    return ty


def _fingerprint(value):
    """What Numba's type of ``value``, made layout-free (:func:`_layout_free`), depends on:
    an array's dtype, dimensions, flags and (1-D) contiguity, a tuple's class and items,
    a scalar's class; anything else by its Numba type itself."""
    if isinstance(value, np.ndarray):
        flags = value.flags
        return (value.dtype, value.ndim, value.ndim < 2 and flags.c_contiguous,
                value.ndim < 2 and flags.f_contiguous, flags.writeable, flags.aligned)
    if isinstance(value, tuple):
        return (type(value),) + tuple(_fingerprint(v) for v in value)
    if isinstance(value, (bool, float, np.number, np.bool_)):
        return type(value)
    if isinstance(value, int):   # a Python int beyond int64 is typed uint64
        return (int, -2 ** 63 <= value < 2 ** 63)
    import numba
    return (object, numba.typeof(value))


class AnyLayout:
    """A Numba kernel called with its 2-D arrays typed as layout 'A', so that the oriented
    views one sweep direction passes (C-ordered, transposed, flipped, cropped) share one
    compiled specialisation instead of compiling one each (with every kernel it calls):
    a first run compiles it once.  Only for kernels whose 2-D arrays are not read in
    vectorised loops (an 'A' array's strides are read at run time).  The arguments at the
    positions in ``literal`` are typed by their value (a strategy: each value compiles its
    own specialisation, and only the code its value reaches).  ``signatures`` (and every
    other attribute) are the dispatcher's."""

    def __init__(self, dispatcher, literal=()):
        self.dispatcher = dispatcher
        self.literal = frozenset(literal)  # positions of arguments typed by their value
        self._entries = {}

    def __call__(self, *args):
        # Numba's typeof of a direction's records (twenty-odd arrays in nested named tuples)
        # took about 0.2 ms a call, once per direction: the compiled entry is found by a
        # fingerprint of what those types depend on (0.014 ms), typed once per new one
        key = tuple((a,) if i in self.literal else _fingerprint(a) for i, a in enumerate(args))
        entry = self._entries.get(key)
        if entry is None:
            import numba
            sig = tuple(numba.types.literal(a) if i in self.literal else
                        _layout_free(numba.typeof(a)) for i, a in enumerate(args))
            # compiled, or loaded from the cache, once per signature
            entry = self._entries[key] = self.dispatcher.compile(sig)
        return entry(*args)

    def __getattr__(self, name):
        return getattr(self.dispatcher, name)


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


def cache_folder(core_dir=None):
    """``skyshade-<version>-<hash>``: the folder of Numba's cache for this plugin version
    (metadata.txt) and these sources (every .py under core/, whose records and tuples
    the cached kernels hold)."""
    import hashlib
    import os

    core_dir = core_dir or os.path.dirname(os.path.abspath(__file__))
    digest = hashlib.sha1()
    for folder, subfolders, names in sorted(os.walk(core_dir)):
        subfolders[:] = sorted(d for d in subfolders if d != "__pycache__")
        for name in sorted(names):
            if name.endswith(".py"):
                rel = os.path.relpath(os.path.join(folder, name), core_dir)
                digest.update(rel.replace(os.sep, "/").encode() + b"\0")
                with open(os.path.join(folder, name), "rb") as f:
                    digest.update(f.read())
    version = "dev"
    try:
        with open(os.path.join(os.path.dirname(core_dir), "metadata.txt"), encoding="utf-8") as f:
            for line in f:
                if line.startswith("version="):
                    version = line.split("=", 1)[1].strip() or version
                    break
    except OSError:
        pass
    return f"skyshade-{version}-{digest.hexdigest()[:12]}"


def key_cache_dir():
    """Point Numba's on-disk cache at :func:`cache_folder` under NUMBA_CACHE_DIR (or under
    core/__pycache__, where Numba writes it otherwise); returns that path.

    Numba checks only a cached kernel's own source file, so after an in-place plugin
    update a kernel whose file had not changed was loaded with the records of the old
    sources (``AttributeError: Can't get attribute 'FarQuery'``): now every version and
    every change of the sources has a cache of its own.  Called before the first kernel
    module is imported; sets NUMBA_CACHE_DIR too, so that child processes (Dask workers,
    qgis_process) use the same folder (a keyed folder is not keyed again)."""
    import os
    import sys

    folder = cache_folder()
    base = os.environ.get("NUMBA_CACHE_DIR") or os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "__pycache__")
    base = os.path.normpath(base)
    if os.path.basename(base).startswith("skyshade-"):   # a keyed folder, handed down
        base = os.path.dirname(base)
    path = os.path.join(base, folder)
    os.environ["NUMBA_CACHE_DIR"] = path
    numba = sys.modules.get("numba")
    if numba is not None:
        numba.config.CACHE_DIR = path
    return path
