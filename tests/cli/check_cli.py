#!/usr/bin/env python3
"""A command's --help and its strict numbers, end to end.

usage: check_cli.py EXE [--arg A]... [--help-has OPT=TEXT]... [--numeric OPT]... [--missing OPT]...

  --arg A            an argument every run gets (a subcommand, a required file)
  --help-has OPT=TEXT  `EXE ARGS --help` exits 0 and its entry for OPT (from
                     the line naming OPT to the next option) contains TEXT
                     (a unit such as "[s]" or a default such as "=1")
  --numeric OPT      `EXE ARGS OPT V` exits 2 with one line on stderr naming
                     OPT, for each bad V: 5x, 80abc, 0x10, 0x0.1, 1e, nan, inf, "" and " 5"
  --missing OPT      `EXE ARGS` (OPT not given) exits 2 with one line naming OPT
Always: `EXE ARGS --no-such-option` exits 2 with one line naming it.
Exit status 0 when every check holds, 1 otherwise (each failure printed).
"""
import re
import subprocess
import sys

BAD_NUMBERS = ["5x", "80abc", "0x10", "0x0.1", "1e", "nan", "inf", "", " 5"]
UNKNOWN = "--no-such-option"


def run(cmd):
    """(exit status, stdout, stderr); a command still running after 15 s (it
    took the bad value and started) is killed and reported as status -1."""
    try:
        r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, timeout=15)
    except subprocess.TimeoutExpired:
        return -1, "", "(still running after 15 s)"
    return r.returncode, r.stdout, r.stderr


def help_entry(text, opt):
    """The help lines from the one that opt begins (its entry, not the usage
    line or another entry's text) up to the next option's line."""
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if re.match(r"\s*(-\w,)?" + re.escape(opt) + r"([\s:=\[]|$)", line):
            entry = [line]
            for nxt in lines[i + 1:]:
                if re.match(r"^\s*-", nxt):
                    break
                entry.append(nxt)
            return "\n".join(entry)
    return None


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    exe, rest = argv[1], argv[2:]
    args, has, numeric, missing = [], [], [], []
    i = 0
    while i < len(rest):
        if rest[i] == "--arg" and i + 1 < len(rest):
            args.append(rest[i + 1])
        elif rest[i] == "--help-has" and i + 1 < len(rest) and "=" in rest[i + 1]:
            has.append(rest[i + 1].split("=", 1))
        elif rest[i] == "--numeric" and i + 1 < len(rest):
            numeric.append(rest[i + 1])
        elif rest[i] == "--missing" and i + 1 < len(rest):
            missing.append(rest[i + 1])
        else:
            print("check_cli.py: bad argument %r" % rest[i], file=sys.stderr)
            return 2
        i += 2
    failures = []
    rc, out, err = run([exe] + args + ["--help"])
    if rc != 0:
        failures.append("--help: exit %d, expected 0 (%s)" % (rc, err.strip()))
    for opt, text in has:
        entry = help_entry(out, opt)
        if entry is None:
            failures.append("--help does not list %s" % opt)
        elif text not in entry:
            failures.append("--help entry of %s lacks %r:\n%s" % (opt, text, entry))
    for opt in numeric:
        if help_entry(out, opt) is None:
            failures.append("--help does not list numeric option %s" % opt)
        for bad in BAD_NUMBERS:
            rc, _, err = run([exe] + args + [opt, bad])
            lines = [x for x in err.splitlines() if x.strip()]
            if rc != 2 or len(lines) != 1 or opt not in lines[0]:
                failures.append("%s %r: exit %d, expected 2 and one line naming %s; stderr: %r" % (opt, bad, rc, opt, err))
    for opt in missing + [UNKNOWN]:
        rc, _, err = run([exe] + args + ([UNKNOWN] if opt == UNKNOWN else []))
        lines = [x for x in err.splitlines() if x.strip()]
        if rc != 2 or len(lines) != 1 or opt not in lines[0]:
            failures.append("%s: exit %d, expected 2 and one line naming %s; stderr: %r"
                            % ("unknown option" if opt == UNKNOWN else "without " + opt, rc, opt, err))
    for f in failures:
        print("FAIL " + f)
    if failures:
        return 1
    print("%s: --help lists %d entries as expected; %d numeric options refuse %d bad numbers each (exit 2); "
          "%d missing options and an unknown one exit 2" % (exe, len(has), len(numeric), len(BAD_NUMBERS), len(missing)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
