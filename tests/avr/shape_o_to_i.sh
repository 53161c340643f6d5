#!/bin/sh
# The real .elf under simavr transforms: htetro-avr-sim --shape O, then
# `htetro shape --port <pty> I` (the core's plan, the firmware's hinge move,
# the simulated switches confirming the lock). Real time, ~10 s.
# usage: shape_o_to_i.sh SIM HTETRO ELF
set -u
SIM=$1; HTETRO=$2; ELF=$3
OUT=$(mktemp); ERR=$(mktemp)
"$SIM" --shape O "$ELF" >"$OUT" 2>"$ERR" &
PID=$!
for i in 1 2 3 4 5 6 7 8 9 10; do [ -s "$OUT" ] && break; sleep 0.2; done
PTY=$(head -1 "$OUT")
[ -n "$PTY" ] || { echo "no pty path from htetro-avr-sim"; cat "$ERR"; kill "$PID"; exit 1; }
"$HTETRO" shape --port "$PTY" I
RC=$?
kill "$PID" 2>/dev/null; wait "$PID" 2>/dev/null
cat "$ERR"; rm -f "$OUT" "$ERR"
exit $RC
