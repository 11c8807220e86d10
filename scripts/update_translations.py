"""`make translations`: refresh the translation catalogues in i18n/ from the plugin's sources.

Every string the plugin marks for translation, ``tr("...")``, ``self.tr("...")`` or
``tr_noop("...")`` with a literal, goes into i18n/skyshade_<locale>.ts under the plugin's one
context (algorithms/i18n.py's CONTEXT, "SkyShade"), with its file and line. A catalogue keeps
the translations of the strings that are still there (new ones come "unfinished", vanished
ones are dropped). Then ``lrelease`` (Qt's, when installed) compiles each .ts to the .qm that
skyshade_plugin.py loads for the user's locale.

pylupdate5 is not used: it files ``self.tr`` under each class's own name and does not know the
plugin's context, so its catalogue would not match what the plugin asks for.

    python3 scripts/update_translations.py [LOCALE ...]   (default: the catalogues in i18n/,
                                                            and always the template skyshade.ts)
"""
import argparse
import ast
import glob
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
I18N = os.path.join(ROOT, "i18n")
CONTEXT = "SkyShade"
MARKERS = {"tr", "tr_noop"}


def source_files(root=ROOT):
    """The plugin's Python files that hold user-facing strings."""
    files = sorted(glob.glob(os.path.join(root, "algorithms", "*.py")))
    # the parameter table's labels, help and rules (translated by the QGIS glue)
    files += [os.path.join(root, f) for f in ("core/run/parameters.py", "skyshade_provider.py",
                                              "skyshade_plugin.py")]
    return [f for f in files if os.path.isfile(f)]


def marked_strings(source, filename="<text>"):
    """[(text, line)] of every marker call whose first argument is a string literal."""
    found = []
    for node in ast.walk(ast.parse(source, filename)):
        if not isinstance(node, ast.Call) or not node.args:
            continue
        f = node.func
        name = f.id if isinstance(f, ast.Name) else f.attr if isinstance(f, ast.Attribute) else None
        arg = node.args[0]
        if name in MARKERS and isinstance(arg, ast.Constant) and isinstance(arg.value, str):
            found.append((arg.value, node.lineno))
    return sorted(found, key=lambda t: t[1])


def collect(root=ROOT):
    """{text: [(relative file, line)]} in the order the strings first appear."""
    messages = {}
    for path in source_files(root):
        rel = os.path.relpath(path, root).replace(os.sep, "/")
        with open(path, encoding="utf-8") as fh:
            for text, line in marked_strings(fh.read(), path):
                messages.setdefault(text, []).append((rel, line))
    return messages


def read_translations(ts_path):
    """{source: translation} of a catalogue's finished and unfinished entries."""
    if not os.path.exists(ts_path):
        return {}
    out = {}
    for msg in ET.parse(ts_path).getroot().iter("message"):
        src, tr = msg.findtext("source"), msg.find("translation")
        if src is not None and tr is not None and (tr.text or ""):
            out[src] = (tr.text, tr.get("type"))
    return out


def write_ts(ts_path, messages, language=None):
    old = read_translations(ts_path)
    ts = ET.Element("TS", version="2.1")
    if language:
        ts.set("language", language)
    ctx = ET.SubElement(ts, "context")
    ET.SubElement(ctx, "name").text = CONTEXT
    for text, places in messages.items():
        msg = ET.SubElement(ctx, "message")
        for rel, line in places:
            # the .ts sits in i18n/, its locations are relative to it
            ET.SubElement(msg, "location", filename="../" + rel, line=str(line))
        ET.SubElement(msg, "source").text = text
        tr = ET.SubElement(msg, "translation")
        if text in old:
            tr.text, kind = old[text]
            if kind:
                tr.set("type", kind)
        else:
            tr.set("type", "unfinished")
    ET.indent(ts) if hasattr(ET, "indent") else None
    body = ET.tostring(ts, encoding="unicode")
    with open(ts_path, "w", encoding="utf-8") as fh:
        fh.write('<?xml version="1.0" encoding="utf-8"?>\n<!DOCTYPE TS>\n' + body + "\n")
    return ts_path


def release(ts_path):
    """Compile ``ts_path`` to .qm with lrelease; the .qm path, or None without lrelease."""
    exe = shutil.which("lrelease") or shutil.which("lrelease-qt5") or shutil.which("lrelease6")
    if exe is None:
        return None
    qm = os.path.splitext(ts_path)[0] + ".qm"
    subprocess.run([exe, "-silent", ts_path, "-qm", qm], check=True)
    return qm


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("locales", nargs="*")
    args = ap.parse_args(argv)
    os.makedirs(I18N, exist_ok=True)
    locales = args.locales or sorted(
        os.path.basename(p)[len("skyshade_"):-3] for p in glob.glob(os.path.join(I18N, "skyshade_*.ts")))
    messages = collect()
    write_ts(os.path.join(I18N, "skyshade.ts"), messages)
    print(f"i18n/skyshade.ts: {len(messages)} strings (the template)")
    for loc in locales:
        path = write_ts(os.path.join(I18N, f"skyshade_{loc}.ts"), messages, loc)
        done = sum(1 for s in read_translations(path).values() if s[1] != "unfinished")
        qm = release(path)
        print(f"i18n/skyshade_{loc}.ts: {done} of {len(messages)} translated"
              + (f" -> {os.path.relpath(qm, ROOT)}" if qm else " (no lrelease: no .qm)"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
