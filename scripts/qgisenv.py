"""The environment for running SkyShade through Debian's qgis_process, in one place.

Used by scripts/env.sh (``eval "$(python3 scripts/qgisenv.py --shell)"``), scripts/demo.py,
scripts/bench.py and tests/conftest.py, so every one of them runs qgis_process the same way:

* ``/usr/bin/qgis_process.bin`` (Debian's ``/usr/bin/qgis_process`` wrapper is broken on 3.22),
* ``QT_QPA_PLATFORM=offscreen``,
* ``QGIS_PLUGINPATH`` = a folder holding a ``skyshade`` symlink to the checkout (the checkout
  itself may have any name),
* its own ``QGIS_CUSTOM_CONFIG_PATH`` (so the user's profile is never touched),
* the virtual environment's site-packages (Numba) on ``PYTHONPATH``,
* ``NUMBA_CACHE_DIR`` under build/, so compiled kernels never land in the source tree.

Only the standard library is used here.
"""
import argparse
import os
import shlex
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PLUGIN_NAME = "skyshade"


def qgis_process_executable():
    """Debian's real binary first; elsewhere (OSGeo4W, QGIS.app, other distros) ``qgis_process``."""
    for candidate in ("/usr/bin/qgis_process.bin", shutil.which("qgis_process.bin"),
                      shutil.which("qgis_process")):
        if candidate and os.path.exists(candidate):
            return candidate
    raise FileNotFoundError(
        "qgis_process not found: install QGIS (Debian: apt-get install qgis python3-qgis "
        "qgis-providers), or run `make venv`.")


def venv_site_packages(venv):
    """site-packages of a virtual environment for this interpreter's Python (by layout; no
    interpreter is started).  Another Python's (a checkout's 3.11 venv seen from a Debian 13
    root's 3.13) would make QGIS's Python import packages built for another version."""
    sp = os.path.join(venv, "lib", f"python{sys.version_info[0]}.{sys.version_info[1]}",
                      "site-packages")
    return [sp] if os.path.isdir(sp) else []


def link_plugin(plugins_dir, root=ROOT):
    """Make ``plugins_dir/skyshade`` a symlink to the checkout; return plugins_dir."""
    os.makedirs(plugins_dir, exist_ok=True)
    link = os.path.join(plugins_dir, PLUGIN_NAME)
    target = os.path.abspath(root)
    if os.path.islink(link):
        if os.readlink(link) == target:
            return plugins_dir
        os.unlink(link)
    elif os.path.exists(link):
        raise FileExistsError(f"{link} exists and is not a symlink; remove it")
    try:
        os.symlink(target, link)
    except FileExistsError:  # another process made it meanwhile
        if not (os.path.islink(link) and os.readlink(link) == target):
            raise
    return plugins_dir


def qgis_process_env(plugins_dir, config_dir, site_dirs=(), numba_cache=None, base=None):
    """An environment dict for running qgis_process.bin with SkyShade loadable."""
    env = dict(os.environ if base is None else base)
    os.makedirs(config_dir, exist_ok=True)
    runtime = os.path.join(config_dir, "runtime")
    os.makedirs(runtime, mode=0o700, exist_ok=True)
    env["QT_QPA_PLATFORM"] = "offscreen"
    env["QGIS_PLUGINPATH"] = os.path.abspath(plugins_dir)
    env["QGIS_CUSTOM_CONFIG_PATH"] = os.path.abspath(config_dir)
    env["QGIS_OPTIONS_PATH"] = os.path.abspath(config_dir)  # pytest-qgis sets it for its own app
    env["XDG_RUNTIME_DIR"] = runtime  # silences "XDG_RUNTIME_DIR not set"
    paths = [os.path.abspath(p) for p in site_dirs]
    if env.get("PYTHONPATH"):
        paths += [p for p in env["PYTHONPATH"].split(os.pathsep) if p and p not in paths]
    if paths:
        env["PYTHONPATH"] = os.pathsep.join(paths)
    if numba_cache:
        os.makedirs(numba_cache, exist_ok=True)
        env["NUMBA_CACHE_DIR"] = os.path.abspath(numba_cache)
    env.pop("QGIS_PREFIX_PATH", None)
    return env


def run_qgis_process(args, env, timeout=600, check=False):
    """Run ``qgis_process.bin ARGS`` (no stdin); return the CompletedProcess (text)."""
    proc = subprocess.run([qgis_process_executable(), *args], env=env, stdin=subprocess.DEVNULL,
                          capture_output=True, text=True, timeout=timeout)
    if check and proc.returncode != 0:
        raise RuntimeError(f"qgis_process {' '.join(args)} exited {proc.returncode}:\n"
                           f"{proc.stdout}\n{proc.stderr}")
    return proc


def enable_plugin(env):
    """``qgis_process plugins enable skyshade`` (stored in the profile under QGIS_CUSTOM_CONFIG_PATH).

    On 3.22 enabling an enabled plugin exits 1 ("Plugin is already enabled!"): that is success.
    """
    proc = run_qgis_process(["plugins", "enable", PLUGIN_NAME], env)
    if proc.returncode != 0 and "already enabled" not in proc.stdout + proc.stderr:
        raise RuntimeError(f"qgis_process plugins enable {PLUGIN_NAME} exited "
                           f"{proc.returncode}:\n{proc.stdout}\n{proc.stderr}")
    return proc


def project_env(root=ROOT, venv=None, enable=True):
    """The env of `make demo` / `make bench`: everything under build/qgis of the checkout."""
    build = os.path.join(root, "build")
    venv = venv or os.environ.get("VENV") or os.path.join(root, ".venv")
    env = qgis_process_env(
        link_plugin(os.path.join(build, "qgis", "plugins"), root),
        os.path.join(build, "qgis", "config"),
        venv_site_packages(venv),
        os.environ.get("NUMBA_CACHE_DIR") or os.path.join(build, "numba-cache"))
    if enable:
        enable_plugin(env)
    return env


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--shell", action="store_true",
                        help="print `export` lines for a POSIX shell (used by scripts/env.sh)")
    parser.add_argument("--no-enable", action="store_true",
                        help="do not run `qgis_process plugins enable skyshade`")
    args = parser.parse_args(argv)
    env = project_env(enable=not args.no_enable)
    keys = ["QT_QPA_PLATFORM", "QGIS_PLUGINPATH", "QGIS_CUSTOM_CONFIG_PATH", "XDG_RUNTIME_DIR",
            "PYTHONPATH", "NUMBA_CACHE_DIR"]
    if args.shell:
        for k in keys:
            if k in env:
                print(f"export {k}={shlex.quote(env[k])}")
        print(f"export QGIS_PROCESS={shlex.quote(qgis_process_executable())}")
    else:
        for k in keys:
            print(f"{k}={env.get(k, '')}")
        print(f"QGIS_PROCESS={qgis_process_executable()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
