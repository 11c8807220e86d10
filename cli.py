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
import os
import signal
import sys
import threading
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


def shown(spec):
    """A parameter's default as ``--help`` shows it (on/off, none, numbers as %g)."""
    d = spec.default
    if spec.is_output:
        return "not written" if spec.optional else "required"
    if spec.cli == "input":
        return "required"
    if d is None:
        return "none"
    if isinstance(d, bool):
        return "on" if d else "off"
    if isinstance(d, float):
        return f"{d:g}"
    return str(d)


def _option(p, algorithm, spec):
    """The command-line option of one parameter of core/run/parameters.py's table: its help
    is QGIS's, followed by its QGIS name and default ("[SECTORS; default: 48]")."""
    from .core.run import parameters as P
    note = (" On the command line repeatable: each --co NAME=VALUE, or several joined by |."
            if spec.name == "CREATION_OPTIONS" else
            " If it exists, an existing file is replaced when the run succeeds."
            if spec.is_output else "")
    text = f"{spec.help_text()}{note} [{spec.name}; default: {shown(spec)}]".replace("%", "%%")
    if spec.cli in ("input", "output"):
        nargs = "?" if spec.optional else None
        p.add_argument(spec.cli, nargs=nargs, default=None, help=text)
        return
    kw = dict(dest=spec.api, help=text, default=spec.default)
    if spec.metavar:
        kw["metavar"] = spec.metavar
    if spec.kind == P.BOOLEAN:
        kw.update(action=argparse.BooleanOptionalAction)
        kw.pop("metavar", None)
    elif spec.name == "CREATION_OPTIONS":
        kw.update(action="append", default=[])
    elif spec.kind == P.ENUM:
        kw.update(type=int, choices=range(len(spec.options)), metavar=spec.name)
        kw["help"] = text.replace(f"[{spec.name};", "[" + ", ".join(
            f"{i} = {o}" for i, o in enumerate(spec.options)) + f"; {spec.name};")
    else:
        kw["type"] = {P.NUMBER: float, P.INTEGER: int, P.BAND: int}.get(spec.kind, str)
    p.add_argument(spec.cli, **kw)


def _algorithm(sub, algorithm, help, description):
    """The subcommand of ``algorithm``: every parameter and output of its table, then the
    command's own options (Dask, quiet)."""
    from .core.run import parameters
    p = sub.add_parser(algorithm, help=help, description=description + " Every parameter of "
                       f"the QGIS algorithm skyshade:{algorithm}, with its default; the "
                       "help/ pages give units and figures.")
    for spec in parameters.parameters(algorithm):
        if spec.cli:
            _option(p, algorithm, spec)
    p.add_argument("--workers", type=int, default=0, metavar="N",
                   help="run the tiles on a local Dask cluster of N worker processes")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run the tiles on a Dask cluster, e.g. tcp://HOST:8786")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar, no log")
    return p


def parser():
    """The command's arguments, made from core/run/parameters.py's table: every parameter of
    the QGIS algorithm with QGIS's default (the API's too), so that --help shows what a run
    uses."""
    top = argparse.ArgumentParser(
        prog="skyshade", description="Terrain shading under a uniform diffuse sky (Kennelly & "
        "Stewart), the SkyShade QGIS algorithms without QGIS.",
        epilog="Exit status: 0 done, 1 failed, 2 bad arguments, 130 cancelled, 143 "
        "terminated. Existing output files are replaced.")
    sub = top.add_subparsers(dest="algorithm", required=True, metavar="ALGORITHM")
    _algorithm(sub, "horizon", "diffuse sky shade by the horizon technique (and the sky-view "
               "factor, horizon angles, openness)",
               "Diffuse sky shade V by the horizon technique (skyshade:horizon).")
    _algorithm(sub, "multihillshade", "diffuse sky shade by the multi-hillshade technique",
               "Diffuse sky shade V2 by a weighted sum of hillshades (skyshade:multihillshade).")
    _algorithm(sub, "pointshade", "hillshade with cast shadows",
               "A single-sun hillshade with cast shadows (skyshade:pointshade).")
    for q in (top, *sub.choices.values()):
        q.allow_abbrev = False   # --sky must never be taken for --sky-view
    return top


def _call(args, progress, executor):
    """The API's file function of the algorithm, every parameter passed by its keyword."""
    from .core.run import api, parameters
    kw = {spec.api: getattr(args, spec.api) for spec in parameters.parameters(args.algorithm)
          if spec.cli and spec.cli not in ("input", "output")}
    kw["creation_options"] = [o.strip() for v in kw.get("creation_options", ())
                              for o in v.split("|") if o.strip()]
    fn = getattr(api, args.algorithm + "_file")
    return fn(args.input, args.output, progress=progress, executor=executor, **kw)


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


def _untracked_locks():
    """Numba's thread pool takes a lock from multiprocessing's default context.  Under
    forkserver (Python 3.14's default on Linux) that is a named semaphore, which the resource
    tracker reports as leaked ("1 leaked semaphore objects") when a signal ends the command
    with os._exit; under fork it has no name.  So the command, a program of its own, takes
    fork as its default; its Dask workers name their context (spawn), and nothing else here
    starts a process."""
    import multiprocessing
    if (multiprocessing.get_start_method(allow_none=True) is None
            and "fork" in multiprocessing.get_all_start_methods()):
        multiprocessing.set_start_method("fork")


def main(argv=None):
    args = parser().parse_args(argv)
    _untracked_locks()
    from .core import numba_runtime
    from .core.run.planning import InputProblem
    bar = None if args.quiet else ProgressBar()
    executor = None
    previous = _install(signal.SIGTERM, _on_sigterm)
    try:
        executor = _executor(args)
        with numba_runtime.CompileWatch(None if args.quiet else lambda: _say_compiling(args, bar)):
            log = _answering_signals(lambda: _call(args, bar, executor))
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


def _answering_signals(run):
    """``run()`` in a worker thread while the main thread waits, so that SIGTERM and Ctrl-C
    are answered at once: a Python signal handler runs only in the main thread, between
    bytecodes, so a run in the main thread would answer only when its kernel returns (the
    kernels release the GIL).  On a signal every temporary file is deleted at once
    (:meth:`core.run.outputs.Unfinished.abandon`; no output is renamed afterwards) and the
    exception goes on to :func:`main`, which exits without waiting for the kernel."""
    from .core.run.outputs import UNFINISHED
    result = {}

    def work():
        try:
            result["value"] = run()
        except BaseException as exc:  # noqa: BLE001  (re-raised in the main thread)
            result["error"] = exc
    worker = threading.Thread(target=work, name="skyshade-run", daemon=True)
    worker.start()
    try:
        while worker.is_alive():
            worker.join(0.25)
    except BaseException:
        UNFINISHED.abandon()
        _answering_signals.abandoned = worker
        raise
    if "error" in result:
        raise result["error"]
    return result["value"]


_answering_signals.abandoned = None


def _exit_now_if_abandoned(status):
    """The process ends here, with ``status``, when a signal abandoned the run in the worker
    thread: while its kernel runs the interpreter would wait for it, or tear it down mid-kernel;
    and a worker that has just returned is still ending (its OpenMP team torn down) after
    ``is_alive()`` turns false, so the interpreter's exit then raced with it and the process
    could abort ("terminate called without an active exception", status -6)."""
    if _answering_signals.abandoned is not None:
        with contextlib.suppress(Exception):
            sys.stdout.flush()
            sys.stderr.flush()
        os._exit(status)


def _say_compiling(args, bar):
    """One stderr line when Numba begins compiling (a first run: an empty cache); the log
    printed at the end says how long it took."""
    if bar is not None and bar.tty and bar.shown >= 0:
        sys.stderr.write("\n")
    print(f"skyshade {args.algorithm}: Numba kernels: compiling, first run only...",
          file=sys.stderr, flush=True)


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
    _exit_now_if_abandoned(status)
    return status


def _finish(bar, executor):
    if bar is not None:
        bar.close()
    if executor is not None:
        with contextlib.suppress(Exception):
            executor.close()


if __name__ == "__main__":
    sys.exit(main())
