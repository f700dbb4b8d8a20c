#!/usr/bin/env bash
# wmm-station against the board image under QEMU (tools/qemu-board), one case per run:
#   weld      weld robots/paper.json for 5 s: exit 0, the log replays bit for bit, the supervisor
#             went armed -> tracking -> safe_stop (stop_request) (boot and idle pass before the
#             station connects: the board leaves them on its first tick)
#   refused   a file the loader refuses never reaches the board; a config the board refuses
#             (a period its scheduler cannot run, sent with --skip-board-checks) is named; a
#             scenario's controller part is checked and sent the same way
#   limits    a robot file's supervisor block reaches the board: a 1 mrad reach limit stops the
#             weld (cause reach); a limit that is zero as a word is refused by the loader and,
#             sent unchecked, by the board naming the field
#   stop      Ctrl-C mid-weld: the station stops the board; the actuator state after the stop is
#             wheels braked, servos holding, torch off (station output and the log's records)
#   segments  weld, clear, a second weld appended to the same log: two segments, both replay
#   killed    QEMU killed mid-weld: the station exits 1 saying the port closed; the log ends
#             after a complete frame and replays up to its last record
#   silent    status on a pseudo-terminal nobody writes to: a timeout message, exit 1
#   reset     a board that resets mid-session: the board's first 3 s after reset (captured from
#             QEMU through a pipe, Hello included, a config sent to make it track) played twice into a pty while the station
#             records: two resets reported, each starts new log segments, all replay
#   operate   the README's commands one by one: status, upload, start, stop, clear, start, stop,
#             record, monitor
# usage: station_qemu.sh CASE SOURCE_DIR IMAGE STATION REPLAY DIR
set -euo pipefail
CASE=$1 SRC=$2 IMAGE=$3 STATION=$4 REPLAY=$5 DIR=$6
for f in "$STATION" "$REPLAY"; do
  [ -x "$f" ] || { echo "station_qemu: $f not found; build the host preset first"; exit 1; }
done
ROBOT=$SRC/robots/paper.json
rm -rf "$DIR"
mkdir -p "$DIR"
fail() { echo "FAIL: $*"; exit 1; }

board_pid=""
start_board() {
  : > "$DIR/board.out"  # exists before the background job opens it (sed below must not fail)
  "$SRC/tools/qemu-board" --image "$IMAGE" > "$DIR/board.out" 2> "$DIR/board.err" &
  board_pid=$!
  for _ in $(seq 100); do
    PORT=$(sed -n '1s/^port: //p' "$DIR/board.out")
    [ -n "$PORT" ] && return 0
    sleep 0.1
  done
  cat "$DIR/board.err"
  fail "tools/qemu-board printed no port within 10 s"
}
stop_board() {
  if [ -n "$board_pid" ]; then
    kill -TERM "$board_pid" 2>/dev/null || true
    wait "$board_pid" 2>/dev/null || true
    board_pid=""
  fi
}
trap stop_board EXIT

# Runs the station, output to $DIR/NAME.out, status in rc.
station() {
  local name=$1
  shift
  rc=0
  "$STATION" "$@" > "$DIR/$name.out" 2>&1 || rc=$?
  cat "$DIR/$name.out"
}

# Starts a weld into LOG in the background (weld_pid, output in $DIR/weld.out); returns once it tracks.
weld_in_background() {
  "$STATION" --port "$PORT" weld "$ROBOT" --log "$1" > "$DIR/weld.out" 2>&1 &
  weld_pid=$!
  for _ in $(seq 100); do grep -q "^weld: tracking" "$DIR/weld.out" && break; sleep 0.1; done
  grep -q "^weld: tracking" "$DIR/weld.out" || { cat "$DIR/weld.out"; fail "weld did not start tracking"; }
}

# Waits for the background weld to end (status in rc) and shows what it printed.
wait_weld() {
  rc=0
  wait "$weld_pid" || rc=$?
  cat "$DIR/weld.out"
}

replay_ok() {  # LOG MIN_TICKS
  local rrc=0
  "$REPLAY" "$1" > "$DIR/replay.txt" 2>&1 || rrc=$?
  cat "$DIR/replay.txt"
  [ $rrc -eq 0 ] || fail "wmm-replay exit $rrc"
  local ticks
  ticks=$(sed -n 's/^replay: \([0-9]*\) ticks, .* fields each: outputs match the log bit for bit$/\1/p' "$DIR/replay.txt")
  [ -n "$ticks" ] || fail "no bit-for-bit verdict"
  [ "$ticks" -ge "$2" ] || fail "only $ticks core ticks replayed (want >= $2)"
  echo "replayed $ticks core ticks bit for bit"
}

case "$CASE" in
  weld)
    start_board
    station weld --port "$PORT" weld "$ROBOT" --log "$DIR/weld.wmmlog" --seconds 5
    [ $rc -eq 0 ] || fail "weld exit $rc"
    grep -q "final state safe_stop (cause stop_request)" "$DIR/weld.out" || fail "weld did not end in safe_stop (stop_request)"
    # What the station saw: the board armed (after boot it holds its built-in config), tracking, stopped.
    grep -q "^states: armed -> tracking -> safe_stop (cause stop_request)$" "$DIR/weld.out" || fail "station's state sequence"
    replay_ok "$DIR/weld.wmmlog" 400
    "$REPLAY" summary "$DIR/weld.wmmlog" > "$DIR/summary.txt"
    cat "$DIR/summary.txt"
    grep -q "^segments: 1" "$DIR/summary.txt" || fail "want one segment"
    states=$(sed -n 's/^  tick [0-9]*: state \(.*\)$/\1/p' "$DIR/summary.txt" | tr '\n' ';')
    # The log starts at the header that echoes the upload; the board tracks at once if it was armed
    # for arm_ticks already (the usual case), else after the rest of them (a slow, loaded host).
    case "$states" in
      "(start) -> tracking;tracking -> safe_stop;" | "(start) -> armed;armed -> tracking;tracking -> safe_stop;") ;;
      *) fail "log's state sequence: $states" ;;
    esac
    echo "weld: armed -> tracking -> safe_stop (stop_request), log replays bit for bit"
    ;;
  refused)
    jq_period() { python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); j["control_period_s"]=0.0125; print(json.dumps(j))' "$1"; }
    jq_period "$ROBOT" > "$DIR/slow.json"
    # Never reaches the board: refused before the port is opened (the port does not even exist).
    station loader --port "$DIR/no-such-port" upload "$DIR/slow.json"
    [ $rc -eq 1 ] || fail "loader refusal exit $rc"
    grep -q "^wmm-station: $DIR/slow.json: /control_period_s: the board's scheduler refuses it" "$DIR/loader.out" ||
      fail "no loader message naming /control_period_s"
    grep -q "no-such-port" "$DIR/loader.out" && fail "the station opened the port for a refused file"
    # The board's own check: the same period sent unchecked.
    start_board
    station board --port "$PORT" upload --skip-board-checks "$DIR/slow.json"
    [ $rc -eq 1 ] || fail "board refusal exit $rc"
    grep -q "the board refused the config: field period" "$DIR/board.out" || fail "the board's refusal is not named"
    # A scenario's controller part: checked the same way, and sent.
    station scen_slow --port "$PORT" upload "$SRC/scenarios/slow-tick.json"
    [ $rc -eq 1 ] || fail "upload of slow-tick.json (50 ms) exit $rc"
    grep -q "^wmm-station: $SRC/scenarios/slow-tick.json: /control_period_s: the board's scheduler refuses it" "$DIR/scen_slow.out" ||
      fail "slow-tick.json: no loader message"
    station scen --port "$PORT" upload "$SRC/scenarios/paper-straight.json"
    [ $rc -eq 0 ] || fail "upload of paper-straight.json exit $rc"
    grep -q "^upload: the board accepted" "$DIR/scen.out" || fail "paper-straight.json not accepted"
    station stop_scen --port "$PORT" stop
    echo "refused: the loader's refusal never reached the board; the board's refusal names field period"
    ;;
  limits)
    # The supervisor block travels in the Config frame and the board runs with it: a reach limit
    # of 1 mrad is left within a few ticks of tracking (the stub servos follow the set-points).
    python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); j["supervisor"]["reach_limit_rad"]=0.001; print(json.dumps(j))' "$ROBOT" > "$DIR/reach.json"
    start_board
    station reach --port "$PORT" weld "$DIR/reach.json" --log "$DIR/reach.wmmlog" --seconds 5
    grep -q "final state safe_stop (cause reach)" "$DIR/reach.out" || fail "the board did not stop on the file's reach limit"
    station clear --port "$PORT" clear
    [ $rc -eq 0 ] || fail "clear exit $rc"
    # Positive in the file, zero as the board's fixed-point word: the loader refuses it, and the
    # board itself refuses it when it is sent unchecked, naming the field.
    python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); j["supervisor"]["reach_limit_rad"]=1e-12; print(json.dumps(j))' "$ROBOT" > "$DIR/zero.json"
    station zero_loader --port "$PORT" upload "$DIR/zero.json"
    [ $rc -eq 1 ] || fail "loader refusal of a zero reach limit exit $rc"
    grep -q "/supervisor/reach_limit_rad: the board refuses it" "$DIR/zero_loader.out" || fail "no loader message"
    station zero_board --port "$PORT" upload --skip-board-checks "$DIR/zero.json"
    [ $rc -eq 1 ] || fail "board refusal of a zero reach limit exit $rc"
    grep -q "the board refused the config: field supervisor.reach_limit_rad" "$DIR/zero_board.out" ||
      fail "the board's refusal does not name supervisor.reach_limit_rad"
    # The board's own limits are back with the paper robot: a weld runs to its stop.
    station again --port "$PORT" weld "$ROBOT" --log "$DIR/again.wmmlog" --seconds 2
    grep -q "final state safe_stop (cause stop_request)" "$DIR/again.out" || fail "the paper robot did not weld after"
    echo "limits: the board stopped on the file's reach limit and refused a zero one by name"
    ;;
  stop)
    start_board
    weld_in_background "$DIR/stop.wmmlog"
    sleep 2
    kill -INT "$weld_pid"
    wait_weld
    [ $rc -eq 0 ] || fail "weld after Ctrl-C exit $rc (want a clean stop)"
    grep -q "^weld: interrupted; .* final state safe_stop (cause stop_request)" "$DIR/weld.out" || fail "no clean stop"
    grep -q "^actuators: wheels braked, servos holding, torch off" "$DIR/weld.out" || fail "actuators not safe after the stop"
    # The log's records after the stop: every one braked (bit 1), holding (bit 2), torch off (bit 0).
    "$REPLAY" decode "$DIR/stop.wmmlog" --csv "$DIR/stop.csv" > /dev/null
    python3 - "$DIR/stop.csv" <<'EOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
after = [r for r in rows if r["state"] == "4"]
assert len(after) >= 5, f"only {len(after)} records in safe_stop"
bad = [r["tick"] for r in after if (int(r["fw_flags"]) & 0b111) != 0b110]
assert not bad, f"records in safe_stop not braked/holding/torch off: ticks {bad[:5]}"
track = [r for r in rows if r["state"] == "3"]
assert track and all(int(r["fw_flags"]) & 1 for r in track), "torch not on while tracking"
print(f"stop: {len(after)} safe_stop records braked, holding, torch off; {len(track)} tracking records with the torch on")
EOF
    ;;
  segments)
    start_board
    station weld1 --port "$PORT" weld "$ROBOT" --log "$DIR/two.wmmlog" --seconds 3
    [ $rc -eq 0 ] || fail "first weld exit $rc"
    station clear --port "$PORT" clear
    [ $rc -eq 0 ] || fail "clear exit $rc"
    station weld2 --port "$PORT" weld "$ROBOT" --log "$DIR/two.wmmlog" --seconds 3 --append
    [ $rc -eq 0 ] || fail "second weld exit $rc"
    "$REPLAY" summary "$DIR/two.wmmlog" > "$DIR/summary.txt"
    cat "$DIR/summary.txt"
    grep -q "^segments: 2" "$DIR/summary.txt" || fail "want two segments"
    replay_ok "$DIR/two.wmmlog" 500
    echo "segments: two welds, two segments, both replay"
    ;;
  killed)
    start_board
    weld_in_background "$DIR/killed.wmmlog"
    sleep 2
    qemu_pid=$(pgrep -P "$board_pid" qemu-system-arm || true)
    [ -n "$qemu_pid" ] || fail "no QEMU under tools/qemu-board"
    kill -KILL "$qemu_pid"
    wait_weld
    [ $rc -eq 1 ] || fail "station exit $rc after QEMU was killed (want 1)"
    grep -q "the port closed" "$DIR/weld.out" || fail "no message that the port closed"
    "$REPLAY" summary "$DIR/killed.wmmlog" > "$DIR/summary.txt"
    cat "$DIR/summary.txt"
    grep -q "^frame errors: 0" "$DIR/summary.txt" || fail "the partial log has a broken frame"
    replay_ok "$DIR/killed.wmmlog" 100
    echo "killed: exit 1, the partial log is whole and replays"
    ;;
  silent)
    # A pseudo-terminal pair held open by python, nothing written to it.
    python3 -c 'import os,sys,time; m,s=os.openpty(); print(os.ttyname(s), flush=True); time.sleep(30)' > "$DIR/pty.txt" &
    pty_pid=$!
    for _ in $(seq 50); do [ -s "$DIR/pty.txt" ] && break; sleep 0.1; done
    PORT=$(cat "$DIR/pty.txt")
    start=$(date +%s)
    station status --port "$PORT" --timeout 1 status
    kill "$pty_pid" 2>/dev/null || true
    [ $rc -eq 1 ] || fail "status on a silent port exit $rc (want 1)"
    grep -q "no valid frame from $PORT within 1 s: wrong port, wrong baud rate, or the board is not running" "$DIR/status.out" ||
      fail "no timeout message"
    [ $(( $(date +%s) - start )) -le 5 ] || fail "status took more than 5 s"
    echo "silent: status timed out with a message, exit 1"
    ;;
  reset)
    # The host preset's wmm-wire-gen writes a config frame (on the board, a start request).
    GEN=$(dirname "$STATION")/../pil/wmm-wire-gen
    [ -x "$GEN" ] || fail "$GEN not found; build the host preset first"
    "$GEN" "$SRC/scenarios/paper-straight-pe.json" 0 "$DIR/config.bin" > /dev/null
    mkfifo "$DIR/link.in" "$DIR/link.out"
    cat "$DIR/link.out" > "$DIR/boot.bin" &
    reader=$!
    ( n=0; while [ ! -s "$DIR/boot.bin" ] && [ $n -lt 50 ]; do sleep 0.1; n=$((n + 1)); done
      cat "$DIR/config.bin"; exec sleep 4 ) > "$DIR/link.in" 2>/dev/null &
    rc=0
    timeout 3 qemu-system-arm -M netduinoplus2 -display none -monitor none -nodefaults -kernel "$IMAGE" \
      -chardev "pipe,id=usart1,path=$DIR/link" -serial chardev:usart1 > "$DIR/qemu.log" 2>&1 || rc=$?
    wait "$reader" || true
    [ -s "$DIR/boot.bin" ] || fail "no capture of the board's boot"
    # Only whole frames: cut the capture after its last delimiter.
    python3 -c 'import sys; p=sys.argv[1]; b=open(p,"rb").read(); open(p,"wb").write(b[:b.rfind(b"\0")+1])' "$DIR/boot.bin"
    python3 - "$DIR/boot.bin" "$DIR/pty.txt" <<'PY' &
import os, sys, time
boot = open(sys.argv[1], "rb").read()
m, s = os.openpty()
open(sys.argv[2], "w").write(os.ttyname(s) + "\n")
time.sleep(1.0)  # the station opens the port
for _ in range(2):  # boot, then a reset: the same bytes again
    for i in range(0, len(boot), 4096):
        os.write(m, boot[i:i + 4096])
        time.sleep(0.01)
    time.sleep(0.5)
time.sleep(3)
PY
    feeder=$!
    for _ in $(seq 50); do [ -s "$DIR/pty.txt" ] && break; sleep 0.1; done
    PORT=$(cat "$DIR/pty.txt")
    station record --port "$PORT" record "$DIR/reset.wmmlog" --seconds 3
    kill "$feeder" 2>/dev/null || true
    [ $rc -eq 0 ] || fail "record exit $rc"
    n=$(grep -c "the board reset (a new Hello" "$DIR/record.out" || true)
    [ "$n" -eq 2 ] || fail "$n resets reported (want 2)"
    "$REPLAY" summary "$DIR/reset.wmmlog" > "$DIR/summary.txt"
    cat "$DIR/summary.txt"
    # Per boot: the boot config's header, then the uploaded config's.
    grep -q "^segments: 4" "$DIR/summary.txt" || fail "want four segments (two per boot)"
    grep -q "^frame errors: 0" "$DIR/summary.txt" || fail "broken frames in the log"
    replay_ok "$DIR/reset.wmmlog" 100
    echo "reset: two resets reported, a new segment at each, all replay"
    ;;
  operate)
    start_board
    station status --port "$PORT" status
    [ $rc -eq 0 ] || fail "status exit $rc"
    grep -q "^state: armed at tick" "$DIR/status.out" || fail "status: the board is not armed after boot"
    grep -q "^status: ticks [1-9]" "$DIR/status.out" || fail "status: no Status figures"
    station upload --port "$PORT" upload "$ROBOT"
    [ $rc -eq 0 ] || fail "upload exit $rc"
    grep -q "^upload: the board accepted" "$DIR/upload.out" || fail "upload not acknowledged"
    station start --port "$PORT" start  # the accepted config was a start request already
    [ $rc -eq 0 ] || fail "start exit $rc"
    grep -Eq "^start: (already tracking|tracking at tick)" "$DIR/start.out" || fail "start: not tracking"
    station stop --port "$PORT" stop
    [ $rc -eq 0 ] || fail "stop exit $rc"
    grep -q "^stop: the board is safe_stop (cause stop_request)" "$DIR/stop.out" || fail "stop: no safe_stop (stop_request)"
    grep -q "^actuators: wheels braked, servos holding, torch off" "$DIR/stop.out" || fail "stop: actuators not safe"
    station start_refused --port "$PORT" start
    [ $rc -eq 1 ] || fail "start from safe_stop exit $rc (want 1)"
    grep -q "clear it first" "$DIR/start_refused.out" || fail "start from safe_stop: no advice"
    station clear --port "$PORT" clear
    [ $rc -eq 0 ] || fail "clear exit $rc"
    grep -q "^clear: armed" "$DIR/clear.out" || fail "clear: not armed"
    station start2 --port "$PORT" start
    [ $rc -eq 0 ] || fail "second start exit $rc"
    grep -q "^start: tracking at tick" "$DIR/start2.out" || fail "second start: not tracking"
    station stop2 --port "$PORT" stop
    [ $rc -eq 0 ] || fail "second stop exit $rc"
    station record --port "$PORT" record "$DIR/more.wmmlog" --seconds 2
    [ $rc -eq 0 ] || fail "record exit $rc"
    grep -Eq "^record: .*: [1-9][0-9]* frames, 0 lost, 0 CRC errors" "$DIR/record.out" || fail "record: frames lost or none"
    # No log header (the board sends one at reset and per upload): check the frames themselves.
    python3 - "$DIR/more.wmmlog" "$DIR/record.out" <<'EOF' || fail "record: the log is not the frames the station counted"
import re, sys
b = open(sys.argv[1], "rb").read()
n = int(re.search(r": (\d+) frames, ", open(sys.argv[2]).read()).group(1))
assert b.endswith(b"\0"), "the log does not end after a frame"
frames = b.count(b"\0")
assert frames == n, f"{frames} frames in the log, the station counted {n}"
print(f"record: {n} frames in the log, ending after the last")
EOF
    station monitor --port "$PORT" monitor --seconds 1
    [ $rc -eq 0 ] || fail "monitor exit $rc"
    grep -q "safe_stop tick" "$DIR/monitor.out" || fail "monitor: no live line"
    echo "operate: status, upload, start, stop, clear, start, stop, record, monitor all as documented"
    ;;
  *) fail "unknown case $CASE" ;;
esac
