#!/usr/bin/env python3
"""Checks the layer rules of docs/architecture.md on every #include line.

usage: check_layers.py [--root DIR]

Scans the C/C++ files under DIR (default: the repository this script is in)
and prints one line per broken rule, "path:line: rule NAME: includes X (why)".
Exit status: 0 when every include keeps the rules, 1 when one does not, 2 for
bad usage. The rules, in the words of docs/architecture.md:

  core-and-link  common/ (the core and the link protocol) includes nothing of
                 the firmware (app/ drivers/ hal/ avr/) or the host
                 (htetro_host/ htetro_sim/).
  firmware       firmware/ includes no host code (htetro_host/ htetro_sim/).
  app            firmware/app/ includes no board (avr/, the AVR board, the
                 SITL board, avr-libc's <avr/...>) and no test doubles (fake_*).
  host-rooms     a host room includes only the htetro_host/ headers of the
                 rooms it may link (base < link, sim < tracking < cli < app).
  host-firmware  only the simulation room includes firmware headers.
"""
import os
import re
import sys

SOURCE_ENDINGS = (".c", ".cc", ".cpp", ".h", ".hh", ".hpp")
SKIP_DIRS = {".git", "build", "third_party", "vendor"}
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^">]+)[">]')

FIRMWARE_PREFIXES = ("app/", "drivers/", "hal/", "avr/")
HOST_PREFIXES = ("htetro_host/", "htetro_sim/")

# Which rooms' htetro_host/ headers a room may include: itself and the rooms
# below it. "sim" covers htetro_sim/ headers; the simavr harness (sim/avr_sim)
# sits above tracking (its bench drives the tracker over the link).
ROOM_MAY_INCLUDE = {
    "base": {"base"},
    "link": {"base", "link"},
    "sim": {"base", "sim"},
    "sim-harness": {"base", "sim", "link", "tracking"},
    "tracking": {"base", "link", "sim", "tracking"},
    "cli": {"base", "link", "sim", "tracking", "cli"},
    "app": {"base", "cli"},
}


def source_files(root):
    for d, dirs, files in os.walk(root):
        dirs[:] = sorted(x for x in dirs if x not in SKIP_DIRS and not x.startswith("build"))
        for f in sorted(files):
            if f.endswith(SOURCE_ENDINGS):
                p = os.path.join(d, f)
                yield os.path.relpath(p, root).replace(os.sep, "/")


def host_header_rooms(root):
    """htetro_host/<name>.hpp -> the room whose include dir holds it."""
    rooms = {}
    host = os.path.join(root, "host")
    if not os.path.isdir(host):
        return rooms
    for room in sorted(os.listdir(host)):
        inc = os.path.join(host, room, "include", "htetro_host")
        if os.path.isdir(inc):
            for f in os.listdir(inc):
                rooms["htetro_host/" + f] = room
    return rooms


def room_of(path):
    """The host room a file belongs to, or None outside host/."""
    parts = path.split("/")
    if parts[0] != "host" or len(parts) < 3:
        return None
    if parts[1] == "sim":
        return "sim-harness" if parts[2] == "avr_sim" else "sim"
    return parts[1]


def broken_rules(path, bracket, target, header_rooms):
    """(rule, why) for each rule the include `target` in `path` breaks."""
    quoted = bracket == '"'
    out = []
    if path.startswith("common/"):
        if quoted and target.startswith(FIRMWARE_PREFIXES + HOST_PREFIXES):
            out.append(("core-and-link", "the core and the link include nothing of the firmware or the host"))
    if path.startswith("firmware/"):
        if quoted and target.startswith(HOST_PREFIXES):
            out.append(("firmware", "the firmware includes no host code"))
    if path.startswith("firmware/app/"):
        base = target.rsplit("/", 1)[-1]
        board = target.startswith("avr/") or base in ("avr_board.hpp", "sitl_board.hpp")
        if board:
            out.append(("app", "the application includes no board"))
        if base.startswith("fake_"):
            out.append(("app", "the application includes no test doubles"))
    room = room_of(path)
    if room in ROOM_MAY_INCLUDE and quoted:
        allowed = ROOM_MAY_INCLUDE[room]
        if target.startswith("htetro_host/"):
            to = header_rooms.get(target)
            if to is not None and to not in allowed:
                out.append(("host-rooms", "the %s room may include only %s" % (room, ", ".join(sorted(allowed)))))
        elif target.startswith("htetro_sim/") and "sim" not in allowed:
            out.append(("host-rooms", "the %s room may include only %s" % (room, ", ".join(sorted(allowed)))))
        elif target.startswith(FIRMWARE_PREFIXES) and not room.startswith("sim"):
            out.append(("host-firmware", "only the simulation room includes firmware headers"))
    return out


def check(root):
    header_rooms = host_header_rooms(root)
    problems = []
    for path in source_files(root):
        if path.startswith("tests/") or path.startswith("tools/"):
            continue  # tests and tools may reach any layer
        with open(os.path.join(root, path), encoding="utf-8", errors="replace") as f:
            for n, line in enumerate(f, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                for rule, why in broken_rules(path, m.group(1), m.group(2), header_rooms):
                    inc = m.group(1) + m.group(2) + (">" if m.group(1) == "<" else '"')
                    problems.append("%s:%d: rule %s: includes %s (%s)" % (path, n, rule, inc, why))
    return problems


def main(argv):
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    args = argv[1:]
    if args[:1] == ["--root"] and len(args) == 2:
        root = args[1]
    elif args:
        print("usage: check_layers.py [--root DIR]", file=sys.stderr)
        return 2
    if not os.path.isdir(root):
        print("check_layers.py: --root %s is not a directory" % root, file=sys.stderr)
        return 2
    problems = check(root)
    for p in problems:
        print(p)
    if problems:
        print("check_layers.py: %d include(s) break the layer rules (docs/architecture.md)" % len(problems))
        return 1
    print("check_layers.py: every include keeps the layer rules")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
