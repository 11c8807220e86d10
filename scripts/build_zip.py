"""`make zip` and `make deploy`: the plugin's file set, zipped or copied.

The zip holds one top folder ``skyshade/`` (the installed plugin's name, whatever this
checkout's folder is called). Only an explicit list of top-level entries ships, and of those
only files git tracks (``git ls-files --cached``), so a stray note or picture, caches, build
output and ignored junk never ship (``--with-untracked`` adds untracked files git does not
ignore, to try a change before committing it). Without git, the folders are walked and the
same exclusions applied.

Of help/, only what the help pages show ships: the HTML pages and the files they embed or link
(images, the example model, the benchmark table), followed from page to page. A Markdown page
they link (help/tradeoff.md, written by `make bench`) ships rendered as HTML (tradeoff.html;
the links to it rewritten) with the images it embeds; what it only links and no page shows
(the paper's single panels) points to the repository instead of shipping. README.md ships with
every file it shows or links under help/ (its Markdown pages rendered, the links rewritten to
them), so that no link of the README inside the zip points at a missing file. Only the standard
library is used.
"""
import argparse
import configparser
import fnmatch
import html
import os
import posixpath
import re
import shutil
import subprocess
import sys
import zipfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import md_to_html  # noqa: E402  (scripts/md_to_html.py)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PLUGIN_NAME = "skyshade"
MAX_BYTES = 25 * 1024 * 1024

# What ships: top-level files and folders.
INCLUDE = ["__init__.py", "metadata.txt", "LICENSE", "icon.png", "icon.svg", "README.md",
           "skyshade_provider.py", "skyshade_plugin.py", "algorithms/", "core/", "help/", "i18n/",
           # `pip install .` from the unpacked zip: the package, the command line, Dask
           "pyproject.toml", "cli.py", "cluster.py", "__main__.py"]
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


def _candidates(root, tracked_only):
    files = None
    if os.path.isdir(os.path.join(root, ".git")) or os.path.isfile(os.path.join(root, ".git")):
        files = _git_files(root, tracked_only)
    if files is None:
        files = _walk_files(root)
    return [f for f in files if _included(f) and not _excluded(f)
            and os.path.isfile(os.path.join(root, f))]


_REF = re.compile(r'(?:src|href)\s*=\s*"([^"]+)"')
_MD_IMG = re.compile(r"!\[[^\]]*\]\(([^)\s]+)\)")
_MD_LINK = re.compile(r"(?<!!)\[[^\]]+\]\(([^)\s]+)\)")
_MD_ANY = re.compile(r"(\]\()([^)\s]+)(\))")
# Markdown pages outside help/ that ship as they are, but with their links followed and rewritten
ROOT_PAGES = ["README.md"]


def _local(ref):
    """The in-package target of a link (no fragment), or None for a URL or an anchor."""
    ref = ref.split("#")[0].split("?")[0]
    if not ref or re.match(r"^[a-z][a-z0-9+.-]*:", ref, re.I) or ref.startswith("/"):
        return None
    return ref


def _rendered_name(rel):
    return rel[:-3] + ".html"


def repository_url(root=ROOT):
    cfg = configparser.ConfigParser()
    cfg.read(os.path.join(root, "metadata.txt"), encoding="utf-8")
    return cfg.get("general", "repository", fallback="").rstrip("/")


def help_contents(root, candidates):
    """{path in the plugin: bytes} for help/: the pages and what they show (module doc)."""
    available = {f for f in candidates if f.startswith("help/")}
    pages = sorted(f for f in available if f.endswith(".html"))
    roots = [f for f in ROOT_PAGES if f in candidates]
    shipped, markdown, queue = set(pages), set(), list(pages) + roots
    while queue:
        rel = queue.pop()
        base = posixpath.dirname(rel)
        with open(os.path.join(root, rel), encoding="utf-8") as f:
            text = f.read()
        if rel in roots:  # the README: everything it shows or links
            refs = [m.group(2) for m in _MD_ANY.finditer(text)] + _REF.findall(text)
        elif rel.endswith(".md"):  # a rendered page ships what it shows and the pages it links
            refs = _MD_IMG.findall(text) + _REF.findall(text) + [
                r for r in _MD_LINK.findall(text) if r.split("#")[0].endswith((".md", ".html"))]
        else:
            refs = _REF.findall(text)
        for ref in refs:
            target = _local(html.unescape(ref))
            if target is None:
                continue
            path = posixpath.normpath(posixpath.join(base, target))
            if path in available and path not in shipped and path not in markdown:
                (markdown if path.endswith(".md") else shipped).add(path)
                if path.endswith((".md", ".html")):
                    queue.append(path)
    repo = repository_url(root)

    def relink(base):
        def url(ref):
            target = _local(ref)
            if target is None:
                return ref
            path = posixpath.normpath(posixpath.join(base, target))
            if path in markdown:
                return ref.replace(posixpath.basename(path),
                                   posixpath.basename(_rendered_name(path)), 1)
            if path in shipped or not repo:
                return ref
            return f"{repo}/blob/main/{path}"  # linked only, shown nowhere: not shipped
        return url

    def relink_html(text, base):
        url = relink(base)
        return _REF.sub(lambda m: m.group(0).replace(
            m.group(1), html.escape(url(html.unescape(m.group(1))))), text)

    out = {}
    for rel in sorted(shipped):
        with open(os.path.join(root, rel), "rb") as f:
            data = f.read()
        if rel.endswith(".html"):
            data = relink_html(data.decode("utf-8"), posixpath.dirname(rel)).encode("utf-8")
        out[rel] = data
    for rel in sorted(markdown):
        base = posixpath.dirname(rel)
        with open(os.path.join(root, rel), encoding="utf-8") as f:
            page = md_to_html.render(f.read(), url=relink(base),
                                     raw_html=lambda block, b=base: relink_html(block, b))
        out[_rendered_name(rel)] = page.encode("utf-8")
    for rel in roots:
        url = relink(posixpath.dirname(rel))
        with open(os.path.join(root, rel), encoding="utf-8") as f:
            text = f.read()
        text = _MD_ANY.sub(lambda m: m.group(1) + url(m.group(2)) + m.group(3), text)
        out[rel] = relink_html(text, posixpath.dirname(rel)).encode("utf-8")
    return out


def plugin_contents(root=ROOT, tracked_only=True):
    """{relative path with '/': bytes, or the source file's path} of the installed plugin."""
    candidates = _candidates(root, tracked_only)
    contents = {f: os.path.join(root, f) for f in candidates if not f.startswith("help/")}
    contents.update(help_contents(root, candidates))
    missing = [r for r in REQUIRED if r not in contents]
    if missing:
        raise SystemExit(f"the plugin lacks {', '.join(missing)} (or they are not tracked)")
    return dict(sorted(contents.items()))


def plugin_files(root=ROOT, tracked_only=True):
    """Relative paths (with '/') of the files that make up the installed plugin."""
    return list(plugin_contents(root, tracked_only))


def build_zip(out_dir=os.path.join(ROOT, "dist"), root=ROOT, tracked_only=True):
    """Write out_dir/skyshade-<version>.zip; return its path."""
    contents = plugin_contents(root, tracked_only)
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, f"{PLUGIN_NAME}-{version(root)}.zip")
    tmp = path + ".part"
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED, compresslevel=9) as zf:
        zf.writestr(zipfile.ZipInfo(f"{PLUGIN_NAME}/"), "")
        for rel, data in contents.items():
            if isinstance(data, bytes):
                zf.writestr(f"{PLUGIN_NAME}/{rel}", data)
            else:
                zf.write(data, f"{PLUGIN_NAME}/{rel}")
    os.replace(tmp, path)
    size = os.path.getsize(path)
    if size > MAX_BYTES:
        os.remove(path)
        raise SystemExit(f"the zip would be {size / 2**20:.1f} MB; the plugin repository takes "
                         "at most 25 MB")
    return path


def deploy(plugins_dir, root=ROOT, tracked_only=True):
    """Copy the plugin's files into plugins_dir/skyshade (replacing what is there)."""
    contents = plugin_contents(root, tracked_only)
    target = os.path.join(plugins_dir, PLUGIN_NAME)
    if os.path.islink(target):
        os.unlink(target)
    elif os.path.isdir(target):
        if os.path.realpath(target) == os.path.realpath(root):
            raise SystemExit(f"{target} is this checkout; not replacing it")
        shutil.rmtree(target)
    for rel, data in contents.items():
        dst = os.path.join(target, rel)
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        if isinstance(data, bytes):
            with open(dst, "wb") as f:
                f.write(data)
        else:
            shutil.copy2(data, dst)
    return target


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out-dir", default=os.path.join(ROOT, "dist"))
    parser.add_argument("--deploy", metavar="PLUGINS_DIR",
                        help="copy into PLUGINS_DIR/skyshade instead of zipping")
    parser.add_argument("--tracked-only", action="store_true",
                        help="ship only files git tracks (the default; kept for old calls)")
    parser.add_argument("--with-untracked", action="store_true",
                        help="also untracked files git does not ignore (to try a change)")
    parser.add_argument("--list", action="store_true", help="print the file set and exit")
    opts = parser.parse_args(argv)
    opts.tracked_only = not opts.with_untracked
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
