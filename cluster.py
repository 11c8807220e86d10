"""SkyShade's tiles as Dask tasks (``skyshade horizon big.vrt v.tif --workers 4`` or
``--scheduler tcp://HOST:8786``; in Python ``horizon_file(..., executor=DaskExecutor(...))``).

A run is planned on the client (scene statistics, far field, tiles: core/run/planning.py), which
also makes the far field's coarse levels once (the pyramid without its first level: 1/60 of
the raster's cells, float32).  Each tile is one task, sent with its windows of those levels
(the last level whole: about (8 K)^2 blocks, K of the plan, however large the raster), a few
per worker at a time, so that the scheduler too holds windows only of the tasks in flight.
The worker opens the DEM itself (the path must be readable on the workers: a shared file
system or object store GDAL reads), reads its window with the halo, makes its window of the
first level from its own read (core/horizon/pyramid.py Pyramid.for_core), computes it with the same
core call as a run in one process (core/run/jobs.py compute_tile) and returns its core cells.
The client gathers them as they finish and is the only process writing the output, into a
temporary file renamed at the end (core/run/api.py write_run): a worker lost mid-run has its
tasks recomputed by Dask, a tile is written once, and a failed or cancelled run deletes the
temporary file.  Memory per worker: one tile and its windows of the levels, bounded by the
tile size and K, not by the raster.
"""
import contextlib
import logging
import secrets
import signal
import socket
import struct
import threading

import numpy as np

from .core.run import jobs
from .core.run.planning import InputProblem

# tasks queued or running per worker: one computing, one or two waiting with their windows
IN_FLIGHT = 3
DASK_MISSING = ("Dask is not installed in this Python. Install it with: python -m pip install "
                "\"dask[array]\" distributed (or pip install \"skyshade[dask]\"), keeping the "
                "NumPy you have")


def tile_task(job, src, tile, pyramid, albedo=None):
    """On a worker: read one tile's window (core + halo) and compute its core cells, sent
    back as float32 (what the output stores: half the bytes, the same file); ``pyramid``:
    the tile's windows of the coarse levels (the first is made here, from ``src``);
    ``albedo``: ALBEDO_RASTER's source (core.run.rasters.AlbedoSource), read here too."""
    z = src.read(tile.r0, tile.r1, tile.c0, tile.c1)
    rho = None if albedo is None else albedo.read(tile.wr0, tile.wr1, tile.wc0, tile.wc1)
    out = jobs.compute_tile(job, tile, z, pyramid, None, rho)
    return {name: [(band, np.asarray(a, dtype=np.float32)) for band, a in bands]
            for name, bands in out.items()}


class DaskExecutor:
    """Runs a job's tiles on a Dask cluster: ``workers`` local worker processes (a
    LocalCluster, one thread each) or an existing ``scheduler`` address."""

    def __init__(self, workers=0, scheduler=None, client=None, timeout=10):
        try:
            from dask import distributed
        except ImportError as exc:
            raise InputProblem("--workers" if workers else "--scheduler", DASK_MISSING.split(
                ". ")[0], DASK_MISSING.split(". ", 1)[1]) from exc
        self.cluster = None
        self.own_client = client is None
        if client is not None:
            self.client = client
        elif scheduler:
            check_scheduler(scheduler, timeout)
            try:
                self.client = distributed.Client(scheduler, timeout=timeout)
            except (OSError, ValueError, TypeError) as exc:
                raise InputProblem("--scheduler", f"no Dask scheduler answers at '{scheduler}' "
                                   f"({exc})", "Start one (dask scheduler) or give its "
                                   "address, e.g. tcp://HOST:8786") from None
        else:
            if int(workers) < 1:
                raise InputProblem("--workers", f"{workers} workers", "Give 1 or more")
            # the workers ignore Ctrl-C (the terminal sends it to them too): the client
            # cancels the run and closes them, without a traceback from each; their logs
            # are silenced (a task's failure still reaches the client, as its exception)
            with _sigint_ignored():
                self.cluster = distributed.LocalCluster(
                    n_workers=int(workers), threads_per_worker=1, processes=True,
                    dashboard_address=None, silence_logs=logging.CRITICAL)
            self.client = distributed.Client(self.cluster)
        self.moved = {}

    def run(self, job, src, deliver, progress=None, albedo=None):
        """Every tile of ``job`` as a task; ``deliver(tile, outputs)`` on the client, in the
        order they finish; ``progress(fraction)`` True cancels (InterruptedError).

        Tasks are submitted as results come in, IN_FLIGHT per worker: a task's windows of
        the coarse levels then live in the scheduler only while it is queued or running
        (all 4,356 tasks of a 100,000^2 run at once would park 50 GB of them there)."""
        from dask.distributed import as_completed
        pyramid = jobs.make_pyramid(job, src.read)
        c = self.client
        [job_f] = c.scatter([job], broadcast=True)
        run_id = secrets.token_hex(4)
        todo = list(enumerate(job.plan.tiles))[::-1]
        tiles = {}
        self.moved = dict(pyramid_bytes=0 if pyramid is None else pyramid.nbytes,
                          window_bytes=0, tiles=len(todo), result_bytes=0)

        def submit():
            i, t = todo.pop()
            windows = None
            if pyramid is not None:
                windows = pyramid.for_core((t.wr0, t.wr1, t.wc0, t.wc1), make=False)
                self.moved["window_bytes"] += windows.nbytes
            f = c.submit(tile_task, job_f, src, t, windows, albedo,
                         key=f"skyshade-{run_id}-tile-{i}", pure=False)
            tiles[f.key] = t
            return f

        def top_up(running):
            wanted = IN_FLIGHT * max(1, len(c.scheduler_info().get("workers", {})))
            return [submit() for _ in range(min(len(todo), wanted - running))]

        running = as_completed(top_up(0))
        try:
            for done, f in enumerate(running, 1):
                out = f.result()
                self.moved["result_bytes"] += sum(a.nbytes for bands in out.values()
                                                  for _, a in bands)
                deliver(tiles.pop(f.key), out)
                f.release()
                if progress is not None and progress(done / self.moved["tiles"]):
                    raise InterruptedError("cancelled")
                running.update(top_up(running.count()))
        except BaseException:
            c.cancel(list(running.futures))
            raise
        finally:
            job_f.release()

    def close(self):
        if self.own_client:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()


@contextlib.contextmanager
def _sigint_ignored():
    """SIGINT ignored while processes are started (they keep it ignored: Python leaves an
    ignored SIGINT so), restored after; a no-op outside the main thread."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def check_scheduler(address, timeout=30):
    """Refuse (InputProblem naming --scheduler) within ``timeout`` seconds an address that
    is not one, where nothing listens, or where what answers is not a Dask scheduler (an
    HTTP server waits for a request, an ssh server sends a banner: Dask's client would wait
    for minutes or try to allocate exabytes). A TCP scheduler sends its handshake first:
    an 8-byte frame length, then that many bytes."""
    from distributed.comm.addressing import parse_address, parse_host_port
    try:
        scheme, location = parse_address(str(address))
        if scheme in ("http", "https"):
            raise ValueError(f"{scheme}:// is a web page (the dashboard?), not Dask's protocol")
        if scheme not in ("tcp", "tls"):
            return  # other transports (inproc, ucx, ws): left to Dask
        host, port = parse_host_port(location)
    except (ValueError, TypeError) as exc:
        raise InputProblem("--scheduler", f"'{address}' is not a scheduler address ({exc})",
                           "Give it as tcp://HOST:PORT, e.g. tcp://10.0.0.5:8786") from None
    fix = "Give the address the scheduler prints (dask scheduler: 'Scheduler at tcp://...')"
    try:
        sock = socket.create_connection((host, int(port)), timeout=timeout)
    except OSError as exc:
        raise InputProblem("--scheduler", f"no Dask scheduler answers at '{address}' ({exc})",
                           "Start one (dask scheduler) or " + fix[0].lower() + fix[1:]) from None
    with sock:
        if scheme == "tls":
            return  # the TLS handshake comes first: left to Dask
        try:
            head = b""
            while len(head) < 8:
                chunk = sock.recv(8 - len(head))
                if not chunk:
                    break
                head += chunk
        except OSError:   # socket.timeout included
            head = None
    if head is None:
        raise InputProblem("--scheduler", f"'{address}' accepts connections but sent nothing "
                           f"in {timeout:g} s: not a Dask scheduler (a web server, the "
                           "dashboard's port?)", fix)
    if len(head) < 8 or not 0 < struct.unpack("<Q", head)[0] < 2**26:
        raise InputProblem("--scheduler", f"'{address}' answers, but not as a Dask scheduler "
                           f"(it sent {head[:8]!r})", fix)
