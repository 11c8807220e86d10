"""SkyShade's tiles as Dask tasks (``skyshade horizon big.vrt v.tif --workers 4`` or
``--scheduler tcp://HOST:8786``; in Python ``horizon_file(..., executor=DaskExecutor(...))``).

A run is planned on the client (scene statistics, far field, tiles: core/planning.py), which
also makes the far field's coarse pyramid once and sends it to every worker once
(``scatter(broadcast=True)``: about 4/15 of the raster's cells, float32).  Each tile is one
task: the worker opens the DEM itself (the path must be readable on the workers: a shared
file system or object store GDAL reads), reads its window with the halo, computes it with
the same core call as a run in one process (core/jobs.py compute_tile) and returns its core
cells.  The client gathers them as they finish and is the only process writing the output,
into a temporary file renamed at the end (core/api.py write_run): a worker lost mid-run has
its tasks recomputed by Dask, a tile is written once, and a failed or cancelled run deletes
the temporary file.  Memory per worker: one tile and the pyramid.
"""
import secrets

import numpy as np

from .core import jobs
from .core.planning import InputProblem

DASK_MISSING = ("Dask is not installed in this Python. Install it with: python -m pip install "
                "\"dask[array]\" distributed (or pip install \"skyshade[dask]\"), keeping the "
                "NumPy you have")


def tile_task(job, src, tile, pyramid):
    """On a worker: read one tile's window (core + halo) and compute its core cells, sent
    back as float32 (what the output stores: half the bytes, the same file)."""
    z = src.read(tile.r0, tile.r1, tile.c0, tile.c1)
    out = jobs.compute_tile(job, tile, z, pyramid)
    return {name: [(band, np.asarray(a, dtype=np.float32)) for band, a in bands]
            for name, bands in out.items()}


class DaskExecutor:
    """Runs a job's tiles on a Dask cluster: ``workers`` local worker processes (a
    LocalCluster, one thread each) or an existing ``scheduler`` address."""

    def __init__(self, workers=0, scheduler=None, client=None, timeout=30):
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
            try:
                self.client = distributed.Client(scheduler, timeout=timeout)
            except OSError as exc:
                raise InputProblem("--scheduler", f"no Dask scheduler answers at '{scheduler}' "
                                   f"({exc})", "Start one (dask scheduler) or give its "
                                   "address, e.g. tcp://HOST:8786") from exc
        else:
            if int(workers) < 1:
                raise InputProblem("--workers", f"{workers} workers", "Give 1 or more")
            self.cluster = distributed.LocalCluster(n_workers=int(workers), threads_per_worker=1,
                                                    processes=True, dashboard_address=None)
            self.client = distributed.Client(self.cluster)
        self.moved = {}

    def run(self, job, src, deliver, progress=None):
        """Every tile of ``job`` as a task; ``deliver(tile, outputs)`` on the client, in the
        order they finish; ``progress(fraction)`` True cancels (InterruptedError)."""
        from dask.distributed import as_completed
        pyramid = jobs.make_pyramid(job, src.read)
        c = self.client
        shared = c.scatter(pyramid, broadcast=True) if pyramid is not None else None
        [job_f] = c.scatter([job], broadcast=True)
        run_id = secrets.token_hex(4)
        tiles = {}
        futures = []
        for i, t in enumerate(job.plan.tiles):
            f = c.submit(tile_task, job_f, src, t, shared, key=f"skyshade-{run_id}-tile-{i}",
                         pure=False)
            tiles[f.key] = t
            futures.append(f)
        self.moved = dict(pyramid_bytes=0 if pyramid is None else pyramid.nbytes,
                          tiles=len(futures))
        try:
            for done, f in enumerate(as_completed(futures), 1):
                out = f.result()
                self.moved["result_bytes"] = self.moved.get("result_bytes", 0) + sum(
                    a.nbytes for bands in out.values() for _, a in bands)
                deliver(tiles[f.key], out)
                f.release()
                if progress is not None and progress(done / len(futures)):
                    raise InterruptedError("cancelled")
        except BaseException:
            c.cancel(futures)
            raise
        finally:
            for f in (shared, job_f):
                if f is not None:
                    f.release()

    def close(self):
        if self.own_client:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()
