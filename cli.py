"""The ``skyshade`` command: the Processing algorithms from a shell, without QGIS.

    skyshade horizon dem.tif v.tif --sectors 48 --sky-view svf.tif
    skyshade multihillshade dem.tif v2.tif --samples 121
    skyshade pointshade dem.tif shade.tif --azimuth 315 --altitude 45
    skyshade horizon big.vrt v.tif --workers 4               (a Dask LocalCluster)
    skyshade horizon big.vrt v.tif --scheduler tcp://HOST:8786

Exit status: 0 done, 1 failed, 2 bad arguments (the message names the parameter and the
fix, as in QGIS), 130 cancelled (Ctrl-C), 143 terminated (SIGTERM). An existing output file
is replaced when the run succeeds; a failed, cancelled or terminated run leaves no output
(and the previous file, if there was one, as it was).
"""
import argparse
import contextlib
import signal
import sys
import time

EXIT_OK, EXIT_FAILED, EXIT_USAGE, EXIT_CANCELLED = 0, 1, 2, 130
EXIT_TERMINATED = 128 + signal.SIGTERM


class ProgressBar:
    """A plain-text bar on stderr, redrawn when the percentage changes (a new line each 10 %
    when stderr is not a terminal)."""

    def __init__(self, stream=sys.stderr, width=30):
        self.stream, self.width = stream, width
        self.start = time.monotonic()
        self.shown = -1
        self.tty = hasattr(stream, "isatty") and stream.isatty()

    def __call__(self, fraction):
        pct = int(100 * max(0.0, min(1.0, fraction)))
        if pct == self.shown or (not self.tty and pct // 10 == self.shown // 10):
            return False
        self.shown = pct
        fill = self.width * pct // 100
        elapsed = time.monotonic() - self.start
        text = f"[{'#' * fill}{'.' * (self.width - fill)}] {pct:3d} %  {elapsed:6.1f} s"
        self.stream.write(("\r" + text) if self.tty else (text + "\n"))
        self.stream.flush()
        return False

    def close(self):
        if self.tty and self.shown >= 0:
            self.stream.write("\n")
            self.stream.flush()


def _common(p, jobs):
    p.add_argument("input", help="the DEM: any raster GDAL reads (GeoTIFF, VRT ...), heights in "
                   "metres on a north-up grid")
    p.add_argument("output", help="the output GeoTIFF (float32, nodata -9999); an existing "
                   "file is replaced")
    p.add_argument("--band", type=int, default=1, help="band holding the heights (default 1)")
    p.add_argument("--z-factor", type=float, default=1.0,
                   help="vertical exaggeration, > 0 (default 1: heights as they are)")
    p.add_argument("--tile-size", type=int, default=jobs.DEFAULT_TILE,
                   help="rows and columns of a tile, cells (default %(default)s; 0 = one piece)")
    p.add_argument("--co", action="append", default=[], metavar="NAME=VALUE",
                   help="GDAL creation option, repeatable (default COMPRESS=DEFLATE, "
                   "PREDICTOR=3, TILED=YES)")
    p.add_argument("--workers", type=int, default=0, metavar="N",
                   help="run the tiles on a local Dask cluster of N worker processes")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run the tiles on a Dask cluster, e.g. tcp://HOST:8786")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar, no log")


def _point_shadow(p):
    p.add_argument("--shadow-weight", type=float, default=0.0,
                   help="point-shadow weight 0..1 (default 0 = off; 0.2 = the paper's 4:1)")
    p.add_argument("--shadow-azimuth", type=float, default=315.0,
                   help="point-shadow azimuth, degrees clockwise from north (default 315)")
    p.add_argument("--shadow-altitude", type=float, default=45.0,
                   help="point-shadow altitude, degrees above the horizon (default 45)")


def parser():
    """The command's arguments; the defaults are the API's (core/jobs.py's constants), so
    that --help shows what a run uses."""
    from .core import jobs
    top = argparse.ArgumentParser(
        prog="skyshade", description="Terrain shading under a uniform diffuse sky (Kennelly & "
        "Stewart), the SkyShade QGIS algorithms without QGIS.",
        epilog="Exit status: 0 done, 1 failed, 2 bad arguments, 130 cancelled, 143 "
        "terminated. Existing output files are replaced.")
    sub = top.add_subparsers(dest="algorithm", required=True, metavar="ALGORITHM")
    h = sub.add_parser("horizon", help="diffuse sky shade by the horizon technique (and the "
                       "sky-view factor, horizon angles)",
                       description="Diffuse sky shade V by the horizon technique (skyshade:horizon).")
    _common(h, jobs)
    h.add_argument("--sectors", type=int, default=jobs.DEFAULT_SECTORS,
                   help=f"azimuth sectors 4..{jobs.MAX_SECTORS} (default %(default)s)")
    h.add_argument("--sector-value", type=int, default=0, choices=(0, 1, 2),
                   help="0 centre ray (default), 1 mean of 4 sub-rays, 2 maximum (the paper's)")
    h.add_argument("--radius", type=float, default=0.0,
                   help="search radius, metres (default 0 = automatic: the far field)")
    h.add_argument("--albedo", type=float, default=1.0, help="reflectance 0..1 (default 1)")
    h.add_argument("--interreflection", action="store_true",
                   help="add terrain-reflected light (Stewart and Langer)")
    h.add_argument("--tolerance", type=float, default=jobs.DEFAULT_TOLERANCE,
                   help="V error the automatic settings may leave, 1e-5..0.1 (default "
                   "%(default)s)")
    _point_shadow(h)
    h.add_argument("--sky-view", metavar="PATH", help="also write the sky-view factor (0..1)")
    h.add_argument("--horizons", metavar="PATH",
                   help="also write the horizon angles, degrees, one band per sector")
    m = sub.add_parser("multihillshade", help="diffuse sky shade by the multi-hillshade technique",
                       description="Diffuse sky shade V2 by a weighted sum of hillshades "
                       "(skyshade:multihillshade).")
    _common(m, jobs)
    m.add_argument("--samples", type=int, default=jobs.DEFAULT_SAMPLES,
                   help="point sources, (m - 1)^2 for an even m: 9, 25, 49, 81, 121 ... "
                   "(default %(default)s)")
    m.add_argument("--no-shadows", action="store_true", help="no cast shadows of the sources")
    m.add_argument("--radius", type=float, default=0.0,
                   help="shadow search radius, metres (default 0 = automatic, exact)")
    _point_shadow(m)
    p = sub.add_parser("pointshade", help="hillshade with cast shadows",
                       description="A single-sun hillshade with cast shadows (skyshade:pointshade).")
    _common(p, jobs)
    p.add_argument("--azimuth", type=float, default=315.0,
                   help="light azimuth, degrees clockwise from north (default 315)")
    p.add_argument("--altitude", type=float, default=45.0,
                   help="light altitude, degrees above the horizon (default 45)")
    p.add_argument("--shadow-darkening", type=float, default=jobs.PAPER_SHADOW_WEIGHT,
                   help="fraction 0..1 by which shadows darken (default %(default)s)")
    p.add_argument("--radius", type=float, default=0.0,
                   help="shadow search radius, metres (default 0 = automatic, exact)")
    for q in (top, *sub.choices.values()):
        q.allow_abbrev = False   # --sky must never be taken for --sky-view
    return top


def _call(args, progress, executor):
    from .core import api
    io = dict(band=args.band, z_factor=args.z_factor, creation_options=args.co,
              progress=progress, executor=executor, tile_size=args.tile_size, radius=args.radius)
    shadow = {} if args.algorithm == "pointshade" else dict(
        shadow_weight=args.shadow_weight, shadow_azimuth=args.shadow_azimuth,
        shadow_altitude=args.shadow_altitude)
    if args.algorithm == "horizon":
        return api.horizon_file(args.input, args.output, sky_view=args.sky_view,
                                horizons=args.horizons, sectors=args.sectors,
                                sector_value=args.sector_value, albedo=args.albedo,
                                interreflection=args.interreflection, tolerance=args.tolerance,
                                **shadow, **io)
    if args.algorithm == "multihillshade":
        return api.multihillshade_file(args.input, args.output, samples=args.samples,
                                       shadows=not args.no_shadows, **shadow, **io)
    return api.pointshade_file(args.input, args.output, azimuth=args.azimuth,
                               altitude=args.altitude, shadow_darkening=args.shadow_darkening,
                               **io)


def _executor(args):
    if not args.workers and not args.scheduler:
        return None
    if args.workers and args.scheduler:
        raise _usage("--workers and --scheduler: give one of them")
    from .cluster import DaskExecutor
    return DaskExecutor(workers=args.workers, scheduler=args.scheduler)


class _usage(Exception):
    pass


class _Terminated(BaseException):
    """SIGTERM, raised in the main thread so that the run unwinds: temporary files deleted,
    the Dask cluster closed."""


def _on_sigterm(signum, frame):
    raise _Terminated()


def main(argv=None):
    args = parser().parse_args(argv)
    from .core.planning import InputProblem
    bar = None if args.quiet else ProgressBar()
    executor = None
    previous = _install(signal.SIGTERM, _on_sigterm)
    try:
        executor = _executor(args)
        log = _call(args, bar, executor)
    except (InputProblem, _usage) as exc:
        return _fail(args, bar, executor, EXIT_USAGE, _one_line(exc))
    except (KeyboardInterrupt, InterruptedError):
        return _fail(args, bar, executor, EXIT_CANCELLED, "cancelled; no output was written.")
    except _Terminated:
        return _fail(args, bar, executor, EXIT_TERMINATED, "terminated; no incomplete output "
                     "was left (an existing file keeps its previous contents).")
    except OSError as exc:   # a full disk, a folder that went away
        return _fail(args, bar, executor, EXIT_FAILED,
                     f"failed: {_one_line(exc)}; no output was written.")
    except Exception as exc:  # noqa: BLE001  (any failure: a message and status 1)
        return _fail(args, bar, executor, EXIT_FAILED, f"failed: {type(exc).__name__}: "
                     f"{_one_line(exc)}; no output was written.")
    finally:
        _install(signal.SIGTERM, previous)
    try:
        _finish(bar, executor)
    except KeyboardInterrupt:   # Ctrl-C while the Dask cluster closes: the outputs are done
        print(f"skyshade {args.algorithm}: interrupted while closing the Dask cluster; the "
              "outputs were written.", file=sys.stderr)
        return EXIT_CANCELLED
    if not args.quiet:
        print(log, file=sys.stderr)
    return EXIT_OK


def _install(signum, handler):
    """Set a signal handler from the main thread; the previous one (None elsewhere)."""
    if handler is None:
        return None
    with contextlib.suppress(ValueError, OSError, TypeError):
        return signal.signal(signum, handler)
    return None


def _one_line(exc, limit=2000):
    text = " ".join(str(exc).split())
    return text if len(text) <= limit else text[:limit - 5] + " ..."


def _fail(args, bar, executor, status, message):
    _finish(bar, executor)
    print(f"skyshade {args.algorithm}: {message}", file=sys.stderr)
    return status


def _finish(bar, executor):
    if bar is not None:
        bar.close()
    if executor is not None:
        with contextlib.suppress(Exception):
            executor.close()


if __name__ == "__main__":
    sys.exit(main())
