#!/usr/bin/python3
"""check_exports.py -- the shared library exports exactly the public API.

The functions declared in the installed headers (include/, read through
GCC's -aux-info from a translation unit that includes every public header)
must be the functions that libscanplane.so exports (nm -D), and the other
way round:
  - declared but not exported: a header that does not wrap its declarations
    in SP_BEGIN_DECLS / SP_END_DECLS (see include/scanplane.h), or a
    declaration without a definition;
  - exported but not declared publicly: an internal function that should be
    `static` or declared in a private header (src/...), or a leak through
    the visibility settings.

usage: check_exports.py --cc GCC --include DIR --lib libscanplane.so
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile


def declared_functions(cc, include_dir):
    """{name: "file:line"} of every non-static function declared in a header
    under include_dir."""
    headers = ["scanplane.h"] + sorted(
        "scanplane/" + h for h in os.listdir(os.path.join(include_dir, "scanplane"))
        if h.endswith(".h"))
    with tempfile.TemporaryDirectory() as tmp:
        src = os.path.join(tmp, "all.c")
        aux = os.path.join(tmp, "aux.txt")
        with open(src, "w") as f:
            for h in headers:
                f.write('#include "%s"\n' % h)
        subprocess.run([cc, "-std=c11", "-I", include_dir, "-aux-info", aux,
                        "-fsyntax-only", src], check=True)
        lines = open(aux).read().splitlines()
    root = os.path.realpath(include_dir)
    decl = {}
    pat = re.compile(r"^/\* (\S+):(\d+):\w+ \*/ (.*?)\b(\w+) \(")
    for line in lines:
        m = pat.match(line)
        if not m:
            continue
        path, lineno, head, name = m.groups()
        if not os.path.realpath(path).startswith(root + os.sep):
            continue
        if re.search(r"\bstatic\b", head):
            continue
        decl[name] = "%s:%s" % (os.path.relpath(path, os.path.dirname(root)), lineno)
    return decl, headers


def exported_symbols(lib):
    out = subprocess.run(["nm", "-D", "--defined-only", lib], check=True,
                         capture_output=True, text=True).stdout
    syms = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 3:
            syms[parts[2].split("@")[0]] = parts[1]
    for s in ("_init", "_fini"):
        syms.pop(s, None)
    return syms


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cc", required=True)
    ap.add_argument("--include", required=True)
    ap.add_argument("--lib", required=True)
    a = ap.parse_args()
    decl, headers = declared_functions(a.cc, a.include)
    syms = exported_symbols(a.lib)
    bad = 0
    for name, where in sorted(decl.items()):
        if name not in syms:
            bad += 1
            print("%s: %s is declared in a public header but libscanplane.so "
                  "does not export it: put the declaration between "
                  "SP_BEGIN_DECLS and SP_END_DECLS (include/scanplane.h) or "
                  "define it" % (where, name))
    for name, kind in sorted(syms.items()):
        if name not in decl:
            bad += 1
            print("libscanplane.so exports %s (nm type %s), which no public "
                  "header declares: make it static, or declare it in a "
                  "private header (src/...) so it stays hidden" % (name, kind))
    print("%d public functions in %d headers, %d exported symbols, %d problems"
          % (len(decl), len(headers), len(syms), bad))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
