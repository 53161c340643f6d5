#!/bin/sh
# htetro-avr-sim FIRMWARE + `htetro track --port <pty>` for one shape (real time).
# usage: track_course.sh SIM HTETRO ELF SHAPE [truth]
# With `truth`, the simulator publishes the plant's pose (--truth-port) and
# track reads it (--truth): the summary must give the true error beside the
# estimate, and the true distance to the last waypoint.
set -u
SIM=$1; HTETRO=$2; ELF=$3; SHAPE=$4; TRUTH=${5:-}
OUT=$(mktemp); ERR=$(mktemp); SUMMARY=$(mktemp)
SIM_ARGS=""; TRACK_ARGS=""
if [ "$TRUTH" = truth ]; then
  PORT=$((20000 + $$ % 20000))  # per process: parallel runs on one machine do not share a port
  SIM_ARGS="--truth-port $PORT"; TRACK_ARGS="--truth udp:$PORT"
fi
"$SIM" --shape "$SHAPE" $SIM_ARGS "$ELF" >"$OUT" 2>"$ERR" &
PID=$!
for i in 1 2 3 4 5 6 7 8 9 10; do [ -s "$OUT" ] && break; sleep 0.2; done
PTY=$(head -1 "$OUT")
[ -n "$PTY" ] || { echo "no pty path from htetro-avr-sim"; cat "$ERR"; kill "$PID"; exit 1; }
"$HTETRO" track --port "$PTY" --shape "$SHAPE" --timeout 120 $TRACK_ARGS >"$SUMMARY" 2>&1
RC=$?
kill "$PID" 2>/dev/null; wait "$PID" 2>/dev/null
cat "$SUMMARY"
cat "$ERR"
if [ "$RC" -eq 0 ] && [ "$TRUTH" = truth ]; then
  grep -q "estimate vs truth: RMS" "$SUMMARY" && grep -q "true distance to the last waypoint" "$SUMMARY" \
    || { echo "track --truth: the summary has no true error"; RC=1; }
fi
rm -f "$OUT" "$ERR" "$SUMMARY"
exit $RC
