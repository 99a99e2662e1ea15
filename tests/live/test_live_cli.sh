#!/usr/bin/env bash
# The live view's bad input through the CLI: each exits 2 with one line naming it,
# before anything is simulated or served.
#   test_live_cli.sh HRCSCAN DATA_DIR WORK_DIR
set -euo pipefail
HRCSCAN="$1" DATA="$2" WORK="$3"
rm -rf "$WORK"; mkdir -p "$WORK/empty-run"
. "$(dirname "$0")/../lib/expect_cli.sh"  # fail, pass, expect_one_line_error
# deploy logs its preflight notes (e.g. --allow-unvalidated-gains) first: its error is the last line.
expect_last_line_error() {  # RC PATTERN COMMAND...
  local want="$1" pattern="$2"; shift 2
  local err rc=0
  err="$("$@" 2>&1 >/dev/null)" || rc=$?
  [ "$rc" -eq "$want" ] || fail "$* exited $rc (expected $want): $err"
  printf '%s\n' "$err" | tail -1 | grep -q -- "$pattern" || fail "$*: '$err' does not end naming '$pattern'"
  echo "ok: exit $want, last line: $(printf '%s\n' "$err" | tail -1)"
}
SCEN="$DATA/stop_scenario.yaml"
ROOT_DATA="$DATA/../../../data"
DEPLOY=("$HRCSCAN" deploy --config "$ROOT_DATA/deploy/loopback.yaml" --params "$ROOT_DATA/params/emulator.yaml"
        --params "$ROOT_DATA/params/paper.yaml" --allow-unvalidated-gains --quiet --log "$WORK/deploy/log.csv")

# A port in use (held by a listener of our own).
python3 -c 'import socket,sys,time
s=socket.socket(); s.bind(("127.0.0.1",0)); s.listen(1); print(s.getsockname()[1], flush=True); time.sleep(60)' \
  > "$WORK/port" &
holder=$!
trap 'kill $holder 2>/dev/null || true' EXIT
for _ in $(seq 50); do [ -s "$WORK/port" ] && break; sleep 0.1; done
PORT="$(cat "$WORK/port")"
expect_one_line_error 2 "127.0.0.1:$PORT: cannot listen" "$HRCSCAN" run "$SCEN" --live "127.0.0.1:$PORT" --out "$WORK/r1"
[ ! -e "$WORK/r1/log.csv" ] || fail "a run with an unbindable --live still simulated"
expect_one_line_error 2 "--live-token: no such token file" \
  "$HRCSCAN" run "$SCEN" --live 127.0.0.1:0 --live-token "$WORK/no-token" --out "$WORK/r2"
expect_one_line_error 2 "$WORK/no-token" \
  "$HRCSCAN" run "$SCEN" --live 127.0.0.1:0 --live-token "$WORK/no-token" --out "$WORK/r2"
expect_one_line_error 2 "--live 0.0.0.0:0: a non-loopback address needs --live-token" \
  "$HRCSCAN" run "$SCEN" --live 0.0.0.0:0 --out "$WORK/r3"
printf '0123456789abcdef-live-token\n' > "$WORK/token"
expect_one_line_error 2 "192.0.2.1:8088: cannot listen" \
  "$HRCSCAN" run "$SCEN" --live 192.0.2.1:8088 --live-token "$WORK/token" --out "$WORK/r5"  # not on this machine
expect_one_line_error 2 "--live 127.0.0.1:http" "$HRCSCAN" run "$SCEN" --live 127.0.0.1:http --out "$WORK/r4"
expect_one_line_error 2 "$WORK/empty-run/log.csv: no tick log here" "$HRCSCAN" view "$WORK/empty-run" --live 127.0.0.1:0
"$HRCSCAN" run "$SCEN" --no-plot --out "$WORK/run" >/dev/null 2>&1 || fail "the scenario does not run"
expect_one_line_error 2 "127.0.0.1:$PORT: cannot listen" "$HRCSCAN" view "$WORK/run" --live "127.0.0.1:$PORT"
# deploy refuses before it touches a device (no emulator runs here: it would wait for haptic packets).
expect_last_line_error 2 "127.0.0.1:$PORT: cannot listen" "${DEPLOY[@]}" --live "127.0.0.1:$PORT"
expect_last_line_error 2 "--live 0.0.0.0:0: a non-loopback address needs --live-token" "${DEPLOY[@]}" --live 0.0.0.0:0
expect_last_line_error 2 "$WORK/no-token: --live-token" "${DEPLOY[@]}" --live 0.0.0.0:0 --live-token "$WORK/no-token"
[ ! -e "$WORK/deploy/log.csv" ] || fail "deploy with a bad --live wrote a tick log"
echo "all live CLI bad-input checks passed"
