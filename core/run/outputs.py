"""Output files written safely, on every face (QGIS algorithms, the ``skyshade`` command, the
Python API and its Dask runs): the checks of an output against the files a run reads and
against the other outputs, and the temporary files a run writes under.

No QGIS import here: algorithms/outputs.py (OutputRaster, check_output_path) and
core/run/rasters.py (RasterWriter) and core/run/api.py (check_outputs) call the same functions, so
that every face refuses the same paths and leaves the same nothing behind.

- An output is written under a hidden temporary name beside its destination
  (``.NAME.skyshade-tmp-PID-TOKEN.EXT``: the process id tells a killed run's leftover from
  a live run's file) and renamed onto it when the run succeeds, so that the destination
  holds the previous file or the complete new one.
- :data:`UNFINISHED` deletes the temporary files of a process on SIGTERM (then lets the
  signal do what it did before); a SIGKILL's leftover is removed by the next run writing
  the same destination (:func:`remove_stale_temporaries`).
- :func:`input_collision` and :func:`output_collision`: an output (or its .aux.xml / .qml)
  that is a file the run reads (GDAL's file list of the input: a VRT's sources; links
  resolved) or that another output writes.
"""
import contextlib
import errno
import os
import secrets
import signal
import threading

import numpy as np

from ..gdal_errors import quiet as gdal_errors_quiet  # (also the glue's name: algorithms/outputs.py)

#: Marks temporary outputs (".name.skyshade-tmp-PID-TOKEN.tif").
TEMP_MARK = ".skyshade-tmp-"


def norm(path):
    """A path as the file system sees it: absolute, links resolved, case folded where the
    file system folds it."""
    return os.path.normcase(os.path.realpath(os.path.abspath(path)))


def written_paths(path):
    """Every file a run writes for one raster output path: the file, its .qml style, its
    .aux.xml."""
    return [path, os.path.splitext(path)[0] + ".qml", path + ".aux.xml"]


def same_file(a, b):
    """Whether two paths name one file (equal once resolved, or the same inode: a hard
    link, a bind mount)."""
    if norm(a) == norm(b):
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:
        return False


def gdal_file_list(path):
    """``path`` and the files GDAL reads for it (a VRT's sources, a shapefile's sidecars, a
    GeoTIFF's .ovr ...); [path] when GDAL cannot open it."""
    files = [path]
    with contextlib.suppress(Exception):
        with gdal_errors_quiet() as gdal:
            ds = gdal.Open(path, gdal.GA_ReadOnly)
            if ds is not None:
                files += [f for f in (ds.GetFileList() or []) if f not in files]
            ds = None
    return files


def input_collision(written, reads):
    """The first (written file, read file, parameter) where a file in ``written`` is one of
    ``reads`` ((parameter, file) pairs), else None."""
    for param, read in reads:
        for w in written:
            if same_file(w, read):
                return w, read, param
    return None


def output_collision(written, others):
    """The first (my file, their file, other output's name) where a file in ``written`` is
    one another output writes (``others``: (name, [files]) pairs), else None."""
    for other, theirs in others:
        for w in written:
            for t in theirs:
                if norm(w) == norm(t):
                    return w, t, other
    return None


def can_create_in(directory, out):
    """Whether a file can be created in ``directory`` (tried: os.access says yes to root on
    a read-only folder, and to every folder of /proc).

    Tried with an unnamed file (Linux's O_TMPFILE) where the file system has them, so that a
    run killed right here leaves nothing; else with a file named as a temporary of ``out``,
    which the next run writing ``out`` removes (:func:`remove_stale_temporaries`)."""
    if not os.path.isdir(directory) or not os.access(directory, os.W_OK):
        return False
    if hasattr(os, "O_TMPFILE"):
        try:
            os.close(os.open(directory, os.O_TMPFILE | os.O_WRONLY, 0o600))
            return True
        except OSError as exc:
            if exc.errno not in (errno.EOPNOTSUPP, errno.EISDIR, errno.EINVAL):
                return False  # refused (read-only, permissions, full): not writable
    probe = temporary_path(out, "-folder")
    try:
        with open(probe, "w"):
            pass
    except OSError:
        return False
    with contextlib.suppress(OSError):
        os.remove(probe)
    return True


def temporary_prefix(path, token):
    """The start of every temporary name for ``path``: hidden, marked with this process's id
    (so that a later run can tell a killed run's leftover from a live one) and a token."""
    directory, base = os.path.split(os.path.abspath(path))
    return os.path.join(directory, f".{os.path.splitext(base)[0]}{TEMP_MARK}{os.getpid()}-"
                                   f"{token}")


def temporary_path(path, tag="", token=None):
    """A name beside ``path`` for writing it, with the same extension."""
    token = token or secrets.token_hex(4)
    return temporary_prefix(path, token) + tag + os.path.splitext(path)[1]


def temporary_files(path, token):
    """This process's temporary files for ``path`` under ``token`` (probes included)."""
    prefix = temporary_prefix(path, token)
    directory, start = os.path.split(prefix)
    try:
        return [os.path.join(directory, n) for n in os.listdir(directory) if n.startswith(start)]
    except OSError:
        return []


def remove_stale_temporaries(path):
    """Delete the temporary files a killed run (SIGKILL, power cut) left beside ``path``:
    those whose process no longer exists. A live run's files are left alone."""
    directory, base = os.path.split(os.path.abspath(path))
    prefix = "." + os.path.splitext(base)[0] + TEMP_MARK
    with contextlib.suppress(OSError):
        for name in os.listdir(directory):
            if not name.startswith(prefix):
                continue
            try:
                pid = int(name[len(prefix):].split("-")[0])
            except ValueError:
                continue
            if pid == os.getpid() or process_alive(pid):
                continue
            with contextlib.suppress(OSError):
                os.remove(os.path.join(directory, name))


def process_alive(pid):
    """Whether process ``pid`` exists (True where that cannot be told cheaply)."""
    if os.name != "posix":
        return True  # no cheap check: leave it (the name never collides with a new run's)
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:
        return True
    return True


class Unfinished:
    """The temporary files of outputs being written, and a SIGTERM handler that deletes them.

    An output registered here has ``temporary_files()``, ``discard()`` and ``owner``.
    SIGTERM (a batch system's or a user's kill) would end the process at once and leave the
    temporary file; the handler removes them, then lets the signal do what it did before (a
    Python handler is called; else the default action ends the process). SIGKILL cannot be
    caught: its leftover is removed by the next run writing there
    (:func:`remove_stale_temporaries`). Handlers can only be set from the main thread
    (qgis_process, scripts, the ``skyshade`` command); QGIS's desktop runs algorithms in
    worker threads, where a SIGTERM ends QGIS itself."""

    def __init__(self):
        self.lock = threading.Lock()
        self.outputs = set()
        self.previous = None
        self.installed = False
        self.deferring = False
        self.pending = False
        self.committing = threading.Lock()  # held while outputs are renamed (deferred)
        self.abandoned = False

    @contextlib.contextmanager
    def deferred(self):
        """SIGTERM held back while several outputs are renamed onto their destinations (all
        of them or none), then answered.  After :meth:`abandon` nothing is renamed."""
        with self.committing:
            if self.abandoned:
                raise InterruptedError("the run was abandoned (SIGTERM or Ctrl-C); "
                                       "no output was renamed")
            self.deferring, self.pending = True, False
            try:
                yield
            finally:
                self.deferring = False
                if self.pending:
                    self.pending = False
                    os.kill(os.getpid(), signal.SIGTERM)

    def abandon(self):
        """Delete every temporary file now, for a main thread that answers a signal while
        the run still works in another thread (the ``skyshade`` command): a rename under
        way is let finish first, none begins afterwards."""
        with self.committing:
            self.abandoned = True
            self.remove_temporaries()

    def remove_temporaries(self):
        for o in list(self.outputs):
            for f in o.temporary_files():
                with contextlib.suppress(OSError):
                    os.remove(f)

    def add(self, output):
        with self.lock:
            self.outputs.add(output)
            if not self.installed and threading.current_thread() is threading.main_thread():
                with contextlib.suppress(ValueError, OSError, AttributeError):
                    self.previous = signal.signal(signal.SIGTERM, self._on_sigterm)
                    self.installed = True

    def remove(self, output):
        with self.lock:
            self.outputs.discard(output)
            if not self.outputs and self.installed and \
                    threading.current_thread() is threading.main_thread():
                with contextlib.suppress(ValueError, OSError, TypeError):
                    signal.signal(signal.SIGTERM, self.previous or signal.SIG_DFL)
                self.installed = False

    def discard_all(self, owner):
        for o in list(self.outputs):
            if o.owner is owner:
                with contextlib.suppress(Exception):
                    o.discard()

    def _on_sigterm(self, signum, frame):
        if self.deferring:
            self.pending = True
            return
        self.remove_temporaries()
        previous = self.previous
        self.installed = False
        restored = previous if previous is not None else signal.SIG_DFL
        with contextlib.suppress(ValueError, OSError, TypeError):
            signal.signal(signal.SIGTERM, restored)
        if callable(previous):
            previous(signum, frame)
            return
        os.kill(os.getpid(), signal.SIGTERM)


UNFINISHED = Unfinished()


def creation_problem(driver, opts, probe, rows, cols, n_bands, nodata):
    """Why ``driver`` cannot write a Float32 raster with creation options ``opts`` (a small
    one, written to ``probe`` and read back, then deleted), or None.

    Options GDAL accepts at creation but fails on when writing (COMPRESS=JPEG on Float32; a
    7-pixel block) are so refused before anything is computed."""
    problem = None
    rows, cols = max(1, min(rows, 64)), max(1, min(cols, 64))
    # GDAL's exceptions off: a Create that fails half-way would otherwise raise again
    # from the half-made dataset's destructor ("Exception ignored in delete_Dataset")
    with gdal_errors_quiet() as gdal:
        gdal.ErrorReset()
        ds = driver.Create(probe, cols, rows, min(n_bands, 2), gdal.GDT_Float32, list(opts))
        if ds is None or gdal.GetLastErrorType() >= gdal.CE_Failure:
            problem = gdal.GetLastErrorMsg() or "the driver refused to create it"
        else:
            for i in range(ds.RasterCount):
                ds.GetRasterBand(i + 1).SetNoDataValue(nodata)
                ds.GetRasterBand(i + 1).WriteArray(np.full((rows, cols), 0.5, np.float32))
            ds.FlushCache()
            if gdal.GetLastErrorType() >= gdal.CE_Failure:
                problem = gdal.GetLastErrorMsg()
        ds = None
        if problem is None:
            if gdal.GetLastErrorType() >= gdal.CE_Failure:
                problem = gdal.GetLastErrorMsg()
            else:
                back = gdal.Open(probe)
                a = None if back is None else back.GetRasterBand(1).ReadAsArray()
                back = None
                if a is None or not np.allclose(a, 0.5):
                    problem = "the values written do not read back"
        with contextlib.suppress(Exception):
            driver.Delete(probe)
    for f in (probe, probe + ".aux.xml"):
        with contextlib.suppress(OSError):
            os.remove(f)
    return problem


def suppress_flush(ds):
    """Tell GDAL not to write a dataset's cached blocks when it is closed (it is about to be
    deleted): GDALDataset::MarkSuppressOnClose, which GTiff honours by skipping its flush.
    Cancelling an 8..1024-band HORIZONS output would otherwise compress every band first
    (0.8 s for 64 bands of 400 x 400). Not in GDAL 3.6's Python API: called through ctypes
    where the library exports it; without it the flush happens, which is only slower."""
    global _suppress
    if _suppress is None:
        _suppress = False
        with contextlib.suppress(Exception):
            import ctypes

            import osgeo._gdal as g
            lib = ctypes.CDLL(g.__file__)
            fn = getattr(lib, "GDALDatasetMarkSuppressOnClose", None)
            if fn is None:
                fn = getattr(lib, "_ZN11GDALDataset19MarkSuppressOnCloseEv")
            fn.argtypes = [ctypes.c_void_p]
            fn.restype = None
            _suppress = fn
    if _suppress:
        with contextlib.suppress(Exception):
            _suppress(int(ds.this))


_suppress = None
