"""Nothing lost on the command line (issue 25): outputs checked against the input and each
other with the QGIS algorithms' code (core/run/outputs.py), one atomic writer (creation options
tried first, a temporary name, SIGTERM and a killed run's leftovers cleaned up, all outputs
committed together or none), one clear line for every refusal, and no hangs on a
--scheduler that is not a Dask scheduler."""
import hashlib
import http.server
import json
import os
import resource
import signal
import socket
import subprocess
import sys
import threading
import time

import pytest
from osgeo import gdal

from conftest import DELFT
from test_cli import BOOT, TESTS, _env, skyshade

gdal.UseExceptions()
FAST = ["--sectors", "8", "-q"]


def _digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def _leftovers(folder):
    return sorted(n for n in os.listdir(folder) if ".skyshade-tmp-" in n)


def _one_line_error(p):
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    assert "Traceback" not in p.stderr and "Exception ignored" not in p.stderr, p.stderr
    return lines[0]


@pytest.fixture
def folder(tmp_path):
    dem = tmp_path / "dem.tif"
    dem.write_bytes(DELFT.read_bytes())
    return tmp_path


def _snapshot(folder):
    return {n: _digest(folder / n) for n in sorted(os.listdir(folder))
            if (folder / n).is_file() and not (folder / n).is_symlink()}


# -- data lost ----------------------------------------------------------------------------

def test_two_outputs_on_one_path_are_refused(folder):
    before = _snapshot(folder)
    p = skyshade("horizon", folder / "dem.tif", folder / "v.tif", "--sky-view",
                 folder / "v.tif", *FAST)
    assert p.returncode == 2
    assert "OUTPUT and SKY_VIEW would both write" in _one_line_error(p)
    p = skyshade("horizon", folder / "dem.tif", folder / "s.tif", "--sky-view",
                 folder / "x.tif", "--horizons", folder / "x.tif", *FAST)
    assert p.returncode == 2 and "SKY_VIEW and HORIZONS" in _one_line_error(p)
    assert _snapshot(folder) == before


def test_a_vrts_source_is_not_overwritten(folder):
    gdal.BuildVRT(str(folder / "dem.vrt"), [str(folder / "dem.tif")]).FlushCache()
    before = _snapshot(folder)
    p = skyshade("horizon", folder / "dem.vrt", folder / "dem.tif", *FAST)
    assert p.returncode == 2
    line = _one_line_error(p)
    assert "OUTPUT:" in line and "which the run reads as INPUT" in line
    assert _snapshot(folder) == before


def test_a_link_to_the_input_is_the_input(folder):
    (folder / "link").mkdir()
    os.symlink(folder / "dem.tif", folder / "link" / "dem.tif")
    before = _snapshot(folder)
    p = skyshade("horizon", folder / "link" / "dem.tif", folder / "dem.tif", *FAST)
    assert p.returncode == 2 and "OUTPUT:" in _one_line_error(p)
    p = skyshade("horizon", folder / "dem.tif", folder / "link" / "dem.tif", *FAST)
    assert p.returncode == 2
    assert _snapshot(folder) == before


# -- files left behind --------------------------------------------------------------------

@pytest.mark.parametrize("make, args, words", [
    (lambda f: (f / "out.tif").mkdir(), ["out.tif"], "OUTPUT: '"),
    (None, ["v.tif", "--co", "BLOCKXSIZE=7"], "CREATION_OPTIONS: GDAL's GTiff driver"),
    (None, ["v.tif", "--sky-view", "s.tif", "--co", "BLOCKXSIZE=7"], "CREATION_OPTIONS"),
])
def test_refusals_are_one_line_and_leave_nothing(folder, make, args, words):
    if make:
        make(folder)
    before = sorted(os.listdir(folder))
    out = [folder / a if a.endswith(".tif") else a for a in args]
    p = skyshade("horizon", folder / "dem.tif", *out, *FAST)
    assert p.returncode == 2
    assert words in _one_line_error(p)
    assert sorted(os.listdir(folder)) == before


def test_proc_is_refused_clearly(folder):
    p = skyshade("horizon", folder / "dem.tif", "/proc/v.tif", *FAST)
    assert p.returncode == 2
    assert "OUTPUT: cannot write into '/proc'" in _one_line_error(p)


def _limited(limit):
    def pre():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)   # a write past the limit: EFBIG
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return pre


def test_a_full_disk_fails_cleanly_and_keeps_the_previous_files(folder):
    """A file-size limit stands for a full disk: the writes fail with EFBIG (ENOSPC's
    twin) once the outputs outgrow it, after the creation options' probe passed."""
    prev = skyshade("horizon", folder / "dem.tif", folder / "v.tif", "--sky-view",
                    folder / "s.tif", "--sectors", "4", "-q")
    assert prev.returncode == 0, prev.stderr
    before = _snapshot(folder)
    p = subprocess.run([sys.executable, "-c", BOOT, "horizon", str(folder / "dem.tif"),
                        str(folder / "v.tif"), "--sky-view", str(folder / "s.tif"), *FAST],
                       capture_output=True, text=True, env=_env(), timeout=600,
                       preexec_fn=_limited(30000), stdin=subprocess.DEVNULL)
    assert p.returncode == 1, p.stderr
    # Debian 13's libtiff (GDAL 3.10) writes "_tiffWriteProc: File too large." itself to the
    # process's stderr, outside GDAL's error handlers; the command's own words are one line
    p.stderr = "\n".join(x for x in p.stderr.splitlines() if not x.startswith("_tiff"))
    line = _one_line_error(p)
    assert "failed: cannot write" in line and "free space" in line
    assert _snapshot(folder) == before          # both previous outputs as they were
    assert _leftovers(folder) == []


def test_a_killed_runs_temporary_is_removed_by_the_next_run(folder):
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    stale = folder / f".v.skyshade-tmp-{dead.pid}-0badf00d.tif"
    stale.write_bytes(b"half a GeoTIFF")
    live = folder / f".v.skyshade-tmp-{os.getppid()}-0000beef.tif"   # a live process's
    live.write_bytes(b"being written")
    p = skyshade("horizon", folder / "dem.tif", folder / "v.tif", *FAST)
    assert p.returncode == 0, p.stderr
    assert not stale.exists() and live.exists()


def _start(folder, *extra):
    return subprocess.Popen([sys.executable, "-c", BOOT, "horizon", str(folder / "dem.tif"),
                             str(folder / "v.tif"), "--sectors", "1024", "--tile-size", "64",
                             "--sky-view", str(folder / "s.tif"), *extra],
                            stderr=subprocess.PIPE, text=True, env=_env())


@pytest.mark.slow
def test_sigterm_mid_run_leaves_the_previous_files_and_no_temporary(folder):
    prev = skyshade("horizon", folder / "dem.tif", folder / "v.tif", "--sky-view",
                    folder / "s.tif", "--sectors", "4", "-q")
    assert prev.returncode == 0
    before = _snapshot(folder)
    proc = _start(folder)
    first = proc.stderr.readline()                 # the bar's first line: tiles under way
    assert first.startswith("["), first
    assert _leftovers(folder), "no temporary file while writing"
    proc.send_signal(signal.SIGTERM)
    rest = proc.stderr.read()
    assert proc.wait(timeout=300) == 128 + signal.SIGTERM, rest
    assert "terminated; no incomplete output was left" in rest
    assert "Traceback" not in rest
    assert _snapshot(folder) == before
    assert _leftovers(folder) == []


# -- tracebacks and confusing answers ------------------------------------------------------

@pytest.mark.parametrize("args", [["--sky-v", "s.tif"], ["--sect", "8"], ["--tile", "64"]])
def test_no_prefix_matching(folder, args):
    args = [folder / a if a.endswith(".tif") else a for a in args]
    p = skyshade("horizon", folder / "dem.tif", folder / "v.tif", *args)
    assert p.returncode == 2
    assert "unrecognized arguments" in p.stderr
    assert not (folder / "v.tif").exists() and not (folder / "s.tif").exists()


def test_help_says_an_existing_output_is_replaced():
    for algorithm in ("horizon", "multihillshade", "pointshade"):
        text = " ".join(skyshade(algorithm, "--help").stdout.split())
        assert "an existing file is replaced" in text


@pytest.mark.parametrize("address, words", [
    ("notaurl", "is not a scheduler address"),
    ("http://127.0.0.1:8787", "is not a scheduler address"),
])
def test_scheduler_not_an_address(folder, address, words):
    p = skyshade("horizon", folder / "dem.tif", folder / "v.tif", "--scheduler", address,
                 *FAST)
    assert p.returncode == 2
    line = _one_line_error(p)
    assert line.startswith("skyshade horizon: --scheduler:") and words in line
    assert not (folder / "v.tif").exists()


class _Server:
    """A listener on 127.0.0.1 (started and stopped by the test) that answers as an HTTP
    server (waits for a request), an ssh server (a banner first) or not at all (closed)."""

    def __init__(self, kind):
        self.kind = kind
        if kind == "http":
            self.httpd = http.server.HTTPServer(("127.0.0.1", 0),
                                                http.server.SimpleHTTPRequestHandler)
            self.port = self.httpd.server_address[1]
            self.thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)
        else:
            self.sock = socket.socket()
            self.sock.bind(("127.0.0.1", 0))
            self.port = self.sock.getsockname()[1]
            if kind == "closed":
                self.sock.close()
                self.thread = None
                return
            self.sock.listen()
            self.thread = threading.Thread(target=self._banner, daemon=True)
        self.thread.start()

    def _banner(self):
        try:
            while True:
                conn, _ = self.sock.accept()
                conn.sendall(b"SSH-2.0-OpenSSH_9.6p1 Debian-4\r\n")
                time.sleep(1)
                conn.close()
        except OSError:
            pass

    def stop(self):
        if self.kind == "http":
            self.httpd.shutdown()
            self.httpd.server_close()
        elif self.kind == "ssh":
            self.sock.close()


@pytest.mark.parametrize("kind, words", [
    ("http", "sent nothing"), ("ssh", "not as a Dask scheduler"), ("closed", "no Dask "
                                                                   "scheduler answers")])
def test_scheduler_that_is_not_dask_is_refused_in_bounded_time(folder, kind, words):
    server = _Server(kind)
    try:
        # the subprocess timeout guards against the hang (main: still waiting after 120 s)
        p = skyshade("horizon", folder / "dem.tif", folder / "v.tif", "--scheduler",
                     f"tcp://127.0.0.1:{server.port}", *FAST, timeout=120)
    finally:
        server.stop()
    assert p.returncode == 2, p.stderr
    line = _one_line_error(p)
    assert "--scheduler:" in line and words in line
    assert "MemoryError" not in line
    assert "Timed out" not in line      # a closed port: refused at once, not after 30 s
    assert list(n for n in os.listdir(folder) if n != "dem.tif") == []


def _dask_env():
    """The workers import the repository as ``skyshade`` by preloading tests/_pkg.py (as in
    tests/test_cluster.py)."""
    env = _env()
    env["DASK_DISTRIBUTED__WORKER__PRELOAD"] = json.dumps(["_pkg"])
    env["PYTHONPATH"] = os.pathsep.join(
        [str(TESTS)] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    env["NUMBA_NUM_THREADS"] = "1"
    return env


@pytest.mark.slow
def test_ctrl_c_with_workers_exits_130_without_a_worker_traceback(folder):
    """The terminal sends SIGINT to the whole process group: the workers ignore it and the
    client cancels the run."""
    proc = subprocess.Popen([sys.executable, "-c", BOOT, "horizon", str(folder / "dem.tif"),
                             str(folder / "v.tif"), "--sectors", "1024", "--tile-size", "32",
                             # 4 sweeps a sector: the run lasts well past the signal
                             "--sector-value", "2", "--radius", "30", "--workers", "2"],
                            stderr=subprocess.PIPE, text=True, env=_dask_env(),
                            start_new_session=True)
    first = ""
    while not first.startswith("["):               # Dask's own notes may come first
        first = proc.stderr.readline()
        assert first, "the run ended before it began"
    # tiles are under way (the first progress line): the signal lands while they run, not
    # after the last (the run's 6 tiles take a second or two once the workers are up)
    time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGINT)             # as Ctrl-C in a terminal does
    rest = proc.stderr.read()
    assert proc.wait(timeout=300) == 130, rest
    assert "Traceback" not in rest and "KeyboardInterrupt" not in rest, rest
    assert "cancelled; no output was written" in rest
    assert sorted(os.listdir(folder)) == ["dem.tif"]


# One kernel call that runs for minutes: the real writers and their temporary files, then a
# Numba loop that releases the GIL (as every kernel of core/ is declared), as a long
# direction of a large tile would be.
LONG_KERNEL = BOOT.replace("from skyshade.cli import main\n", (
    "import numba, time\n"
    "@numba.njit(nogil=True)\n"
    "def spin(n):\n"          # a chain of dependent multiplies: about 1 ns each
    "    x = numba.uint64(1)\n"
    "    for i in range(n):\n"
    "        x = x * numba.uint64(6364136223846793005) + numba.uint64(1442695040888963407)\n"
    "    return x\n"
    "spin(10)\n"
    "import skyshade.core.run.jobs as jobs\n"
    "original = jobs.compute_tile\n"
    "def slow_tile(*a, **k):\n"
    "    print('kernel under way', file=sys.stderr, flush=True)\n"
    "    spin(200_000_000_000)\n"
    "    return original(*a, **k)\n"
    "jobs.compute_tile = slow_tile\n"
    "from skyshade.cli import main\n"))


@pytest.mark.parametrize("signum, status, words", [
    (signal.SIGTERM, 128 + signal.SIGTERM, "terminated; no incomplete output was left"),
    (signal.SIGINT, 130, "cancelled; no output was written")])
def test_a_signal_is_answered_during_a_long_kernel(folder, signum, status, words):
    proc = subprocess.Popen([sys.executable, "-c", LONG_KERNEL, "horizon",
                             str(folder / "dem.tif"), str(folder / "v.tif"), "--sectors", "8",
                             "--sky-view", str(folder / "s.tif"), "-q"],
                            stderr=subprocess.PIPE, text=True, env=_env())
    try:
        line = proc.stderr.readline()
        assert line.startswith("kernel under way"), line + proc.stderr.read()
        assert _leftovers(folder), "no temporary file while writing"
        proc.send_signal(signum)
        # the kernel has minutes to go: answered at once, not when it returns
        rest = proc.communicate(timeout=20)[1]
    finally:
        proc.kill()
    assert proc.returncode == status, rest
    assert words in rest and "Traceback" not in rest, rest
    assert len(rest.strip().splitlines()) == 1, rest
    assert _leftovers(folder) == []
    assert sorted(os.listdir(folder)) == ["dem.tif"]


def test_every_kernel_releases_the_gil():
    """The command line answers signals while a kernel runs (cli._answering_signals) only
    because the kernels release the GIL; QGIS's window stays live for the same reason."""
    import ast
    core = TESTS.parent / "core"
    held, seen = [], 0
    for path in sorted(core.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            for d in getattr(node, "decorator_list", ()):
                if isinstance(d, ast.Call) and getattr(d.func, "id", "") == "njit":
                    seen += 1
                    if not any(k.arg == "nogil" and getattr(k.value, "value", False)
                               for k in d.keywords):
                        held.append(f"{path.relative_to(core)}:{node.name}")
    assert seen > 20 and held == []
