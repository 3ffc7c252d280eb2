#!/usr/bin/python3
"""check_manpage.py -- docs/scanplane.1 stays in sync with the program.

  - every verb of `scanplane --help` has a `.SS VERB` section, and every
    section is a verb;
  - every option that `scanplane VERB --help` names is described in that
    verb's section or under COMMON OPTIONS;
  - every option the page defines (the tag of a .TP paragraph) exists: in
    that verb's --help, or for COMMON OPTIONS in some verb's --help;
  - the .TH line carries the program's version;
  - groff formats the page without warnings (when groff is installed).

usage: check_manpage.py --cli scanplane --man docs/scanplane.1
A failure says which option of which verb to document (or remove) where.
"""
import argparse
import re
import shutil
import subprocess
import sys

OPTION = re.compile(r"(?<![\w-])(--[a-z][a-z0-9-]*|-[a-zA-Z])(?![\w-])")


def run(cli, *args):
    p = subprocess.run([cli, *args], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("check_manpage: %s %s failed: %s" % (cli, " ".join(args), p.stderr))
    return p.stdout


def verbs_of(cli):
    text = run(cli, "--help")
    tail = text.split("verbs:", 1)[1]
    verbs = []
    for line in tail.splitlines():
        m = re.match(r"^  ([a-z]+)\s{2,}\S", line)
        if m:
            verbs.append(m.group(1))
        elif verbs and not line.strip():
            break
    return verbs, text


def plain(roff):
    """Man source to searchable text: font escapes dropped, \\- as -."""
    s = re.sub(r"\\f[BIRP]", "", roff)
    s = s.replace("\\-", "-").replace("\\(em", "-")
    return s


def sections(lines):
    """{'COMMON OPTIONS': [...], 'verb:render': [...], ...} of man source lines."""
    out, key, in_verbs = {}, None, False
    for line in lines:
        if line.startswith(".SH "):
            name = line[4:].strip().strip('"')
            in_verbs = name == "VERBS"
            key = None if in_verbs else name
        elif line.startswith(".SS ") and in_verbs:
            key = "verb:" + line[4:].strip().strip('"')
        if key:
            out.setdefault(key, []).append(line)
    return out


def defined_options(lines):
    """Options in the tag line that follows each .TP."""
    found = []
    for i, line in enumerate(lines):
        if line.strip() == ".TP" and i + 1 < len(lines):
            found += OPTION.findall(plain(lines[i + 1]))
    return found


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", required=True)
    ap.add_argument("--man", required=True)
    a = ap.parse_args()
    src = open(a.man).read()
    lines = src.splitlines()
    sec = sections(lines)
    problems = []
    verbs, top_help = verbs_of(a.cli)
    man_verbs = [k[5:] for k in sec if k.startswith("verb:")]
    for v in verbs:
        if v not in man_verbs:
            problems.append("verb '%s' (scanplane --help) has no '.SS %s' section under "
                            ".SH VERBS in %s" % (v, v, a.man))
    for v in man_verbs:
        if v not in verbs:
            problems.append("%s describes a verb '%s' that scanplane --help does not list"
                            % (a.man, v))
    common = plain("\n".join(sec.get("COMMON OPTIONS", [])))
    common_tokens = set(OPTION.findall(common))
    helps = {}
    for v in verbs:
        helps[v] = run(a.cli, v, "--help")
        text = plain("\n".join(sec.get("verb:" + v, [])))
        have = set(OPTION.findall(text)) | common_tokens
        for opt in sorted(set(OPTION.findall(helps[v]))):
            if opt not in have:
                problems.append("option %s of 'scanplane %s --help' is not described in %s: "
                                "add it to the '.SS %s' section (or to COMMON OPTIONS)"
                                % (opt, v, a.man, v))
        for opt in sorted(set(defined_options(sec.get("verb:" + v, [])))):
            if opt not in OPTION.findall(helps[v]):
                problems.append("%s, section '%s', describes option %s, which 'scanplane %s "
                                "--help' does not have: remove it or add it to the program"
                                % (a.man, v, opt, v))
    all_help = set(o for h in helps.values() for o in OPTION.findall(h))
    for opt in sorted(set(defined_options(sec.get("COMMON OPTIONS", [])))):
        if opt not in all_help:
            problems.append("%s, COMMON OPTIONS, describes %s, which no verb's --help has"
                            % (a.man, opt))
    for opt in sorted(set(OPTION.findall(top_help))):
        if opt not in OPTION.findall(plain("\n".join(sec.get("SYNOPSIS", [])))):
            problems.append("option %s of 'scanplane --help' is missing from the SYNOPSIS of %s"
                            % (opt, a.man))
    version = run(a.cli, "--version").split()[-1]
    th = next((l for l in lines if l.startswith(".TH ")), "")
    if '"scanplane %s"' % version not in th:
        problems.append("%s: the .TH line should name \"scanplane %s\" (scanplane --version): %s"
                        % (a.man, version, th))
    if shutil.which("groff"):
        g = subprocess.run(["groff", "-man", "-Tutf8", "-ww", "-z", a.man],
                           capture_output=True, text=True)
        if g.returncode != 0 or g.stderr.strip():
            problems.append("groff warns about %s:\n%s" % (a.man, g.stderr))
    for p in problems:
        print(p)
    print("%d verbs, %d options checked, %d problems" %
          (len(verbs), sum(len(set(OPTION.findall(h))) for h in helps.values()), len(problems)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
