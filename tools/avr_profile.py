#!/usr/bin/env python3
"""Groups an htetro-avr-sim cycle profile by the ELF's functions.

Usage: tools/avr_profile.py PROFILE FIRMWARE.elf [--region tick|core|link|bus|other|all] [--top N] [--per-tick TICKS]

PROFILE is what `HTETRO_AVR_PROFILE=PROFILE htetro-avr-sim --bench FIRMWARE.elf`
writes (lines "region byte_address cycles"). Prints the functions with the
most cycles in the region, their share, and (with --per-tick) cycles per tick.
"""
import argparse
import bisect
import subprocess
import sys


def symbols(elf):
    out = subprocess.run(["avr-nm", "-n", "-S", "-C", elf], check=True, capture_output=True, text=True).stdout
    syms = []
    for line in out.splitlines():
        parts = line.split(None, 3)
        if len(parts) == 4 and parts[2].lower() in "tw":
            syms.append((int(parts[0], 16), int(parts[1], 16), parts[3]))
        elif len(parts) == 3 and parts[1].lower() in "tw":
            syms.append((int(parts[0], 16), 0, parts[2]))
    syms.sort()
    return syms


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("profile")
    ap.add_argument("elf")
    ap.add_argument("--region", default="tick")
    ap.add_argument("--top", type=int, default=40)
    ap.add_argument("--per-tick", type=float, default=0.0)
    a = ap.parse_args()
    try:
        syms = symbols(a.elf)
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"avr_profile: cannot read the symbols of {a.elf}: {e}", file=sys.stderr)
        return 2
    starts = [s[0] for s in syms]
    by_fn = {}
    total = 0
    with open(a.profile) as f:
        for line in f:
            region, addr, cycles = line.split()
            if a.region != "all" and region != a.region:
                continue
            addr, cycles = int(addr, 16), int(cycles)
            total += cycles
            k = bisect.bisect_right(starts, addr) - 1
            name = syms[k][2] if k >= 0 else "?"
            by_fn[name] = by_fn.get(name, 0) + cycles
    for name, c in sorted(by_fn.items(), key=lambda kv: -kv[1])[: a.top]:
        per = f"{c / a.per_tick:10.0f}/tick" if a.per_tick else ""
        print(f"{c:12d} {100.0 * c / max(total, 1):5.1f} % {per}  {name[:110]}")
    print(f"{total:12d} total ({a.region})" + (f", {total / a.per_tick:.0f}/tick" if a.per_tick else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
