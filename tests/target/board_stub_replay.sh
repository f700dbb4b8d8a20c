#!/bin/sh
# The board build's flight-recorder log replays bit for bit (issue 5): the board image with stub
# sensors (wmm_board_stub, firmware/board/stub_sensors.hpp) runs under QEMU with USART1 on a pipe.
# Once it has said Hello, the "operator station" sends a config frame (wmm-wire-gen, no sensor
# frames): on the board a config is a start request, so after 50 armed ticks the image tracks.
# Everything the image sends on USART1 is captured; wmm-replay must then find at least MIN core
# ticks, all matching bit for bit, no gaps.
# usage: board_stub_replay.sh QEMU IMAGE WIRE_GEN REPLAY SCENARIO DIR SECONDS MIN
set -eu
QEMU=$1 IMAGE=$2 GEN=$3 REPLAY=$4 SCENARIO=$5 DIR=$6 SECONDS_RUN=$7 MIN=$8
for f in "$GEN" "$REPLAY"; do
  [ -x "$f" ] || { echo "board_stub_replay: $f not found; build the host preset first"; exit 1; }
done
rm -rf "$DIR"
mkdir -p "$DIR"
"$GEN" "$SCENARIO" 0 "$DIR/in.bin"
mkfifo "$DIR/link.in" "$DIR/link.out"
cat "$DIR/link.out" > "$DIR/capture.wmmlog" &
reader=$!
# Bytes sent before the image's USART1 runs are lost: wait for its first bytes (Hello), then send
# the config and keep the FIFO open, silent, longer than QEMU runs.
( n=0; while [ ! -s "$DIR/capture.wmmlog" ] && [ $n -lt 50 ]; do sleep 0.1; n=$((n + 1)); done
  cat "$DIR/in.bin"; exec sleep $((SECONDS_RUN + 5)) ) > "$DIR/link.in" 2>/dev/null &
writer=$!
rc=0
timeout "$SECONDS_RUN" "$QEMU" -M netduinoplus2 -display none -monitor none -nodefaults -kernel "$IMAGE" \
  -chardev "pipe,id=usart1,path=$DIR/link" -serial chardev:usart1 > "$DIR/qemu.log" 2>&1 || rc=$?
kill "$writer" 2>/dev/null || true
wait "$reader" 2>/dev/null || true
echo "QEMU: $rc (124 = stopped by timeout, expected)"
# The capture ends where QEMU was stopped, possibly inside a frame: keep it up to the last frame
# delimiter (a recorder stopped mid-frame), so that the log has no truncated tail.
python3 - "$DIR/capture.wmmlog" <<'EOF'
import sys
p = sys.argv[1]
b = open(p, "rb").read()
open(p, "wb").write(b[: b.rfind(b"\0") + 1])
EOF
"$REPLAY" summary "$DIR/capture.wmmlog" | tee "$DIR/summary.txt"
rrc=0
"$REPLAY" "$DIR/capture.wmmlog" > "$DIR/replay.txt" 2>&1 || rrc=$?
cat "$DIR/replay.txt"
[ $rrc -eq 0 ] || { echo "FAIL: wmm-replay exit $rrc"; exit 1; }
ticks=$(sed -n 's/^replay: \([0-9]*\) ticks, .* fields each: outputs match the log bit for bit$/\1/p' "$DIR/replay.txt")
[ -n "$ticks" ] || { echo "FAIL: no bit-for-bit verdict"; exit 1; }
grep -q "^gaps: 0" "$DIR/summary.txt" || { echo "FAIL: the capture has gaps"; exit 1; }
[ "$ticks" -ge "$MIN" ] || { echo "FAIL: only $ticks core ticks (want >= $MIN)"; exit 1; }
echo "board stub log: $ticks core ticks replay bit for bit, 0 gaps"
