#!/bin/sh
# htetro-avr-sim FIRMWARE + `htetro track --port <pty>` for one shape (real time).
# usage: track_course.sh SIM HTETRO ELF SHAPE
set -u
SIM=$1; HTETRO=$2; ELF=$3; SHAPE=$4
OUT=$(mktemp); ERR=$(mktemp)
"$SIM" --shape "$SHAPE" "$ELF" >"$OUT" 2>"$ERR" &
PID=$!
for i in 1 2 3 4 5 6 7 8 9 10; do [ -s "$OUT" ] && break; sleep 0.2; done
PTY=$(head -1 "$OUT")
[ -n "$PTY" ] || { echo "no pty path from htetro-avr-sim"; cat "$ERR"; kill "$PID"; exit 1; }
"$HTETRO" track --port "$PTY" --shape "$SHAPE" --timeout 120
RC=$?
kill "$PID" 2>/dev/null; wait "$PID" 2>/dev/null
cat "$ERR"; rm -f "$OUT" "$ERR"
exit $RC
