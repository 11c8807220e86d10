"""`make zip` and `make deploy`: the plugin's file set, zipped or copied.

The zip holds one top folder ``skyshade/`` (the installed plugin's name, whatever this
checkout's folder is called). Only an explicit list of top-level entries ships, and of those
only files git tracks or would track (``git ls-files --cached --others --exclude-standard``),
so caches, build output and ignored junk never ship; ``--tracked-only`` leaves out untracked
files too (use it for releases). Without git, the folders are walked and the same exclusions
applied. Only the standard library is used.
"""
import argparse
import configparser
import fnmatch
import os
import shutil
import subprocess
import sys
import zipfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PLUGIN_NAME = "skyshade"
MAX_BYTES = 25 * 1024 * 1024

# What ships: top-level files and folders.
INCLUDE = ["__init__.py", "metadata.txt", "LICENSE", "icon.png", "icon.svg", "README.md",
           "skyshade_provider.py", "skyshade_plugin.py", "algorithms/", "core/", "help/"]
REQUIRED = ["__init__.py", "metadata.txt", "LICENSE"]
# Never ships, even inside an included folder.
EXCLUDE_PARTS = {"__pycache__", ".git", ".venv", "build", "dist", "tests", "data", "scripts",
                 ".ci", ".pytest_cache"}
EXCLUDE_GLOBS = ["*.pyc", "*.pyo", "*.nbi", "*.nbc", "*.aux.xml", "*~", ".DS_Store", "*.swp"]


def version(root=ROOT):
    cfg = configparser.ConfigParser()
    cfg.read(os.path.join(root, "metadata.txt"), encoding="utf-8")
    return cfg.get("general", "version")


def _excluded(rel):
    parts = rel.split("/")
    if any(p in EXCLUDE_PARTS for p in parts):
        return True
    return any(fnmatch.fnmatch(parts[-1], g) for g in EXCLUDE_GLOBS)


def _included(rel):
    return any(rel == i or (i.endswith("/") and rel.startswith(i)) for i in INCLUDE)


def _git_files(root, tracked_only):
    cmd = ["git", "-C", root, "ls-files", "-z", "--cached"]
    if not tracked_only:
        cmd += ["--others", "--exclude-standard"]
    try:
        out = subprocess.run(cmd, capture_output=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    return sorted({f for f in out.decode("utf-8").split("\0") if f})


def _walk_files(root):
    found = []
    for entry in INCLUDE:
        path = os.path.join(root, entry.rstrip("/"))
        if os.path.isfile(path):
            found.append(entry)
        elif os.path.isdir(path):
            for d, dirs, files in os.walk(path):
                dirs[:] = [x for x in dirs if x not in EXCLUDE_PARTS]
                for f in files:
                    found.append(os.path.relpath(os.path.join(d, f), root).replace(os.sep, "/"))
    return sorted(found)


def plugin_files(root=ROOT, tracked_only=False):
    """Relative paths (with '/') of the files that make up the installed plugin."""
    files = None
    if os.path.isdir(os.path.join(root, ".git")) or os.path.isfile(os.path.join(root, ".git")):
        files = _git_files(root, tracked_only)
    if files is None:
        files = _walk_files(root)
    files = [f for f in files if _included(f) and not _excluded(f)
             and os.path.isfile(os.path.join(root, f))]
    missing = [r for r in REQUIRED if r not in files]
    if missing:
        raise SystemExit(f"the plugin lacks {', '.join(missing)} (or they are not tracked)")
    return files


def build_zip(out_dir=os.path.join(ROOT, "dist"), root=ROOT, tracked_only=False):
    """Write out_dir/skyshade-<version>.zip; return its path."""
    files = plugin_files(root, tracked_only)
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, f"{PLUGIN_NAME}-{version(root)}.zip")
    tmp = path + ".part"
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED, compresslevel=9) as zf:
        zf.writestr(zipfile.ZipInfo(f"{PLUGIN_NAME}/"), "")
        for rel in files:
            zf.write(os.path.join(root, rel), f"{PLUGIN_NAME}/{rel}")
    os.replace(tmp, path)
    size = os.path.getsize(path)
    if size > MAX_BYTES:
        os.remove(path)
        raise SystemExit(f"the zip would be {size / 2**20:.1f} MB; the plugin repository takes "
                         "at most 25 MB")
    return path


def deploy(plugins_dir, root=ROOT, tracked_only=False):
    """Copy the plugin's files into plugins_dir/skyshade (replacing what is there)."""
    files = plugin_files(root, tracked_only)
    target = os.path.join(plugins_dir, PLUGIN_NAME)
    if os.path.islink(target):
        os.unlink(target)
    elif os.path.isdir(target):
        if os.path.realpath(target) == os.path.realpath(root):
            raise SystemExit(f"{target} is this checkout; not replacing it")
        shutil.rmtree(target)
    for rel in files:
        dst = os.path.join(target, rel)
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        shutil.copy2(os.path.join(root, rel), dst)
    return target


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out-dir", default=os.path.join(ROOT, "dist"))
    parser.add_argument("--deploy", metavar="PLUGINS_DIR",
                        help="copy into PLUGINS_DIR/skyshade instead of zipping")
    parser.add_argument("--tracked-only", action="store_true",
                        help="ship only files git tracks (releases)")
    parser.add_argument("--list", action="store_true", help="print the file set and exit")
    opts = parser.parse_args(argv)
    if opts.list:
        print("\n".join(plugin_files(ROOT, opts.tracked_only)))
    elif opts.deploy:
        print(deploy(os.path.expanduser(opts.deploy), ROOT, opts.tracked_only))
    else:
        path = build_zip(opts.out_dir, ROOT, opts.tracked_only)
        print(f"{path} ({os.path.getsize(path) / 1024:.0f} KiB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
