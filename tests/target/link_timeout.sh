#!/bin/sh
# The QEMU image's link timeout over USART1: a host that sends the config and 20 sensor frames
# and then goes quiet (keeping the link open) must see the firmware fault with cause link
# (ErrorReport fault, detail 5) about 5 s later, torch off in the last frame.
# usage: link_timeout.sh QEMU IMAGE WIRE_GEN WIRE_DUMP SCENARIO DIR
set -eu
QEMU=$1 IMAGE=$2 GEN=$3 DUMP=$4 SCENARIO=$5 DIR=$6
for f in "$GEN" "$DUMP"; do
  [ -x "$f" ] || { echo "link_timeout: $f not found; build the host preset first"; exit 1; }
done
rm -rf "$DIR"
mkdir -p "$DIR"
"$GEN" "$SCENARIO" 20 "$DIR/in.bin"
mkfifo "$DIR/link.in" "$DIR/link.out"
cat "$DIR/link.out" > "$DIR/out.bin" &
reader=$!
# The writer waits for the firmware's Hello (bytes sent before its USART runs are lost, as the
# PIL host knows), then keeps the FIFO open after the frames (no end of file) longer than QEMU runs.
( n=0; while [ ! -s "$DIR/out.bin" ] && [ $n -lt 50 ]; do sleep 0.1; n=$((n + 1)); done
  cat "$DIR/in.bin"; exec sleep 15 ) > "$DIR/link.in" 2>/dev/null &
writer=$!
rc=0
timeout 9 "$QEMU" -M netduinoplus2 -display none -monitor none -nodefaults -kernel "$IMAGE" \
  -chardev "pipe,id=usart1,path=$DIR/link" -serial chardev:usart1 \
  -semihosting-config enable=on,target=native > "$DIR/qemu.log" 2>&1 || rc=$?
kill "$writer" 2>/dev/null || true
wait "$reader" 2>/dev/null || true
echo "QEMU: $rc (124 = stopped by timeout, expected)"
"$DUMP" -v "$DIR/out.bin" > "$DIR/dump.txt" || true
tail -n 5 "$DIR/dump.txt"
grep -q "error code 7 detail 5" "$DIR/dump.txt" || { echo "FAIL: no ErrorReport fault with cause link"; exit 1; }
grep -q "summary: .* tracking 20 safe_stop 0 fault 1 torch_on 20 decoder_errors 0" "$DIR/dump.txt" ||
  { echo "FAIL: expected 20 tracking frames, then one fault frame with the torch off"; exit 1; }
echo "link timeout: fault (cause link) after the host went quiet"
