#!/usr/bin/env bash
# End-to-end tests of the flatflight program: outputs, exit codes, messages, and that a failed
# run leaves no half-written file. Prints "N passed, N failed".
set -u
BIN="$1"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   - $1"; }
bad() { fail=$((fail + 1)); echo "FAIL - $1"; }

# expect_error NAME NEEDLE ARGS... : non-zero exit, message on stderr containing NEEDLE.
expect_error() {
  local name="$1" needle="$2"
  shift 2
  local err rc
  err=$("$BIN" "$@" 2>&1 >/dev/null)
  rc=$?
  if [ "$rc" -ne 0 ] && grep -qF -- "$needle" <<<"$err"; then ok "$name"; else
    bad "$name (rc=$rc, stderr: $err)"; fi
}

# reference: header, row count, Fig. 4 range.
out=$("$BIN" reference)
[ "$(head -1 <<<"$out")" = "t_s,pn_m,pe_m,pd_m,vn_mps,ve_mps,vd_mps,psi_rad,thrust_N,roll_rad,pitch_rad,yaw_rate_radps" ] \
  && ok "reference header" || bad "reference header"
[ "$(wc -l <<<"$out")" -eq 1502 ] && ok "reference: one lap at 100 Hz" || bad "reference rows $(wc -l <<<"$out")"
awk -F, 'NR>1 { if ($10 > 0.0873 || $10 < -0.0873 || $11 > 0.0873 || $11 < -0.0873) bad=1; if ($8 != 0) bad=1 }
         END { exit bad }' <<<"$out" && ok "reference: roll, pitch within 5 deg, psi = 0" || bad "reference range"
"$BIN" reference --out "$TMP/ref.csv" && cmp -s "$TMP/ref.csv" <(printf '%s\n' "$out") \
  && ok "reference --out equals stdout" || bad "reference --out"
"$BIN" reference --set trajectory.heading=rotating | awk -F, 'NR>2 && $8 != 0 { moved=1 } END { exit !moved }' \
  && ok "reference with rotating heading" || bad "reference rotating"

# reference --plot: the paper's Fig. 4 as a PNG, no CSV on stdout without --out.
out=$("$BIN" reference --plot "$TMP/fig4.png")
[ -s "$TMP/fig4.png" ] && [ "$(head -c 4 "$TMP/fig4.png" | tail -c 3)" = "PNG" ] \
  && grep -q "wrote $TMP/fig4.png" <<<"$out" && ! grep -q "t_s," <<<"$out" \
  && ok "reference --plot writes Fig. 4" || bad "reference --plot ($out)"
expect_error "reference --plot needs .png" "name a .png file" reference --plot "$TMP/fig4.jpg"
[ -z "$(ls -A "$TMP" | grep flatflight-reference)" ] && ok "reference --plot leaves no temporary" \
  || bad "reference --plot temporary left"

# No shell between flatflight and the plotting script: a quote in a path is a character.
mkdir -p "$TMP/it's"
"$BIN" reference --plot "$TMP/it's/fig4 \$(touch pwned).png" >/dev/null 2>&1 \
  && [ -s "$TMP/it's/fig4 \$(touch pwned).png" ] && [ ! -e pwned ] && [ ! -e "$TMP/pwned" ] \
  && ok "reference --plot into a path with a quote and \$()" || bad "reference --plot quoted path"
"$BIN" fly --set simulation.duration_s=2 --plot --out "$TMP/it's/run" >/dev/null 2>&1 \
  && [ -s "$TMP/it's/run/errors.png" -o -n "$(ls "$TMP/it's/run/"*.png 2>/dev/null)" ] \
  && ok "fly --plot --out with a quote in the path" || bad "fly --plot --out it's"

# One version: the file VERSION.
[ "$("$BIN" --version)" = "$(cat "$(dirname "$0")/../../VERSION")" ] && ok "--version is VERSION" \
  || bad "--version: $("$BIN" --version)"

# A FIFO or a directory named as an input file is refused by its type, never read (no hang).
mkfifo "$TMP/spec.fifo"
err=$(timeout 10 "$BIN" campaign "$TMP/spec.fifo" --out "$TMP/fifo-out" 2>&1)
rc=$?
[ "$rc" -eq 1 ] && grep -qF "is a FIFO, not a regular file" <<<"$err" \
  && ok "campaign spec as a FIFO: refused" || bad "campaign FIFO (rc=$rc: $err)"
err=$(timeout 10 "$BIN" plan --set trajectory.type=waypoints --set "trajectory.waypoints_file=$TMP/spec.fifo" 2>&1)
rc=$?
[ "$rc" -eq 1 ] && grep -qF "is a FIFO" <<<"$err" && ok "waypoints_file as a FIFO: refused" \
  || bad "waypoints FIFO (rc=$rc: $err)"
expect_error "a directory as a samples file" "is a directory, not a regular file" \
  plan --set trajectory.type=samples --set "trajectory.samples_file=$TMP"

# config --reference: the field lists' table of every key.
"$BIN" config --reference | grep -qF '| `controller.pid.kp` | 3 numbers | `[18.75, 18.75, 18.75]` |' \
  && ok "config --reference lists every key" || bad "config --reference"
expect_error "negative PID gains" "controller.pid." config --set 'controller.pid.kp=[-5,-5,-5]'

# gains
"$BIN" gains | grep -q "closed-loop eigenvalues" && ok "gains prints eigenvalues" || bad "gains"

# Bad input: clear message, non-zero exit, no output file.
expect_error "zero mass" "vehicle.mass_kg = 0" reference --set vehicle.mass_kg=0 --out "$TMP/m.csv"
expect_error "a flight shorter than its bound names the real bound" "must be in [1e-6, 1e5] s" \
  fly --set simulation.duration_s=1e-9 --out "$TMP/short"
printf 'flights: 2\n' >"$TMP/two.yaml"
expect_error "--replay -1 is refused as negative, not wrapped" "--replay: Value -1" \
  campaign "$TMP/two.yaml" --replay -1 --out "$TMP/neg-replay"
expect_error "negative mass" "must be > 0" fly --set vehicle.mass_kg=-1 --out "$TMP/neg"
expect_error "NaN" "must be a finite number" reference --set trajectory.alpha_m=.nan
expect_error "text for a number" "trajectory.lap_s = 'abc'" reference --set trajectory.lap_s=abc
expect_error "unknown key" "unknown key 'trajectory.speed'" reference --set trajectory.speed=3
printf 'vehicle:\n  mass_kg: 1.5\n  colour: red\n' >"$TMP/bad.yaml"
expect_error "unknown key in a file" "unknown key 'vehicle.colour'" gains --config "$TMP/bad.yaml"
expect_error "more thrust than the vehicle has" "N (every rotor at vehicle.max_speed_radps)" reference --set trajectory.lap_s=2 \
  --set trajectory.alpha_m=0 --set trajectory.beta_m=0 --set trajectory.gamma_m=-1 --out "$TMP/thrust.csv"
expect_error "infeasible tilt names the peak, its time and the fix" "tilt needs 57.36 deg at t = 0.5 s, beyond 35 deg (vehicle.max_tilt_deg)" reference --set trajectory.lap_s=4 --out "$TMP/tilt.csv"
# reference, check and plan judge the vehicle as the controller believes it: a controller told
# 20% more mass than the plant's feeds forward 1.2 m g at the start (1.2 * 1.5 * 9.80665 N).
thrust0=$("$BIN" reference --set trajectory.type=hover --set environment.mismatch.mass_fraction=0.2 | sed -n 2p | cut -d, -f9)
"$BIN" plan --set trajectory.type=waypoints | head -1 | grep -q "vehicle as the controller believes it (scenario paper)" \
  && python3 -c "import sys; sys.exit(abs(float('$thrust0') - 1.2 * 1.5 * 9.80665) > 1e-9)" \
  && ok "reference: the believed vehicle's thrust ($thrust0 N), as plan says it judges by" \
  || bad "reference thrust $thrust0 is not the believed vehicle's"
printf 'pn_m,pe_m,pd_m\n0,0,-1\n1e308,0,-1\n0,1,-1\n' >"$TMP/far.csv"
expect_error "a waypoint at 1e308 m is refused, not asserted" "waypoints_ned_m[1] = [1e+308, 0, -1] m is not allowed" \
  fly --set trajectory.type=waypoints --set trajectory.waypoints_file="$TMP/far.csv" --out "$TMP/far"
expect_error "free fall" "free fall" reference --set trajectory.alpha_m=0 --set trajectory.beta_m=0 \
  --set trajectory.lap_s=4 --set trajectory.gamma_m=0.99362 --set reference.rate_hz=1000 \
  --set vehicle.min_speed_radps=0 --out "$TMP/ff.csv"
expect_error "fly refuses an infeasible trajectory" "(trajectory.lap_s=5.1," fly \
  --set trajectory.lap_s=4 --out "$TMP/fly_bad"
for f in m.csv thrust.csv tilt.csv ff.csv; do
  [ ! -e "$TMP/$f" ] && ok "no $f after failure" || bad "$f was written"
done
[ ! -e "$TMP/neg" ] && [ ! -e "$TMP/fly_bad" ] && ok "no run directory after a refused flight" || bad "run dir written"
[ -z "$(find "$TMP" -name '.*.*')" ] && ok "no temporary or staging files" || bad "temporary files left"
rc=0; "$BIN" fly --set vehicle.mass_kg --out "$TMP/noeq" >/dev/null 2>&1 || rc=$?
[ "$rc" -eq 2 ] && [ ! -e "$TMP/noeq" ] && ok "--set without '=': exit 2" || bad "--set without = (rc=$rc)"
printf '? []\n' >"$TMP/key.yaml"
expect_error "a key that is not a word" "keys must be plain words" config --config "$TMP/key.yaml"
expect_error "a null value" "must have a value" config --set vehicle.mass_kg=~
expect_error "a 16 GB latency buffer is refused" "simulation.physics_rate_hz = 1e+10" fly \
  --set simulation.physics_rate_hz=1e10 --set simulation.duration_s=0.001 --out "$TMP/big"
expect_error "1e10 reference rows are refused" "at most 1e7 rows" reference --set reference.rate_hz=1e5 \
  --set reference.duration_s=1e5 --out "$TMP/rows.csv"
head -c 2000000 /dev/zero | tr '\0' '#' >"$TMP/huge.yaml"
expect_error "a 2 MB config is refused" "1 MiB" config --config "$TMP/huge.yaml"
expect_error "non-physical inertia" "at most the sum of the other two" fly --set vehicle.Jz_kgm2=0.07 \
  --out "$TMP/inertia"
mkdir -p "$TMP/home" && echo precious >"$TMP/home/notes.txt"
expect_error "a directory flatflight did not write is not replaced" "notes.txt" fly --out "$TMP/home"
[ "$(cat "$TMP/home/notes.txt")" = precious ] && ok "the foreign directory is intact" || bad "foreign dir touched"
rc=0; "$BIN" reference --bogus >/dev/null 2>&1 || rc=$?
[ "$rc" -eq 2 ] && ok "unknown flag: exit 2" || bad "unknown flag (rc=$rc)"
rc=0; "$BIN" >/dev/null 2>&1 || rc=$?
[ "$rc" -eq 2 ] && ok "no subcommand: exit 2" || bad "no subcommand (rc=$rc)"
"$BIN" fly --help >/dev/null && ok "help exits 0" || bad "help exit code"

# Several --config files merge in order; `config` shows the result.
printf 'vehicle:\n  preset: racer_5in\ntrajectory:\n  lap_s: 9\n' >"$TMP/veh.yaml"
printf 'trajectory:\n  alpha_m: 2\n' >"$TMP/mis.yaml"
"$BIN" config --config "$TMP/veh.yaml" --config "$TMP/mis.yaml" >"$TMP/merged.yaml" \
  && grep -q "preset: racer_5in" "$TMP/merged.yaml" && grep -q "lap_s: 9" "$TMP/merged.yaml" \
  && grep -q "alpha_m: 2" "$TMP/merged.yaml" \
  && ok "config: two --config files merged (vehicle file + mission file)" || bad "config merge"

# plan: times chosen to the limits, a corridor met, pieces and profile written, replayable.
PLAN=(--set trajectory.type=waypoints --set trajectory.time_allocation=fastest
      --set trajectory.max_speed_mps=1.5 --set trajectory.corridor_m=0.05)
"$BIN" plan "${PLAN[@]}" --out "$TMP/plan" >"$TMP/plan.txt" && grep -q "^  feasible" "$TMP/plan.txt" \
  && grep -q "waypoints inserted to meet corridor_m" "$TMP/plan.txt" \
  && [ "$(head -1 "$TMP/plan/pieces.csv")" = "segment,axis,t0_s,duration_s,c0_m,c1_m,c2_m,c3_m,c4_m,c5_m,c6_m,c7_m" ] \
  && awk -F, 'NR>1 { v = sqrt($5^2 + $6^2 + $7^2); if (v > peak) peak = v } END { exit !(peak > 1.45 && peak <= 1.5) }' "$TMP/plan/profile.csv" \
  && ok "plan: fastest times reach max_speed_mps (1.45-1.5 m/s), corridor met, files written" \
  || bad "plan ($(cat "$TMP/plan.txt"))"
"$BIN" config "${PLAN[@]}" >"$TMP/planned.yaml" \
  && "$BIN" config --config "$TMP/planned.yaml" >"$TMP/planned2.yaml" \
  && cmp -s "$TMP/planned.yaml" "$TMP/planned2.yaml" \
  && grep -q "segment_s chosen by time_allocation=fastest" "$TMP/planned.yaml" \
  && ok "plan: the planned config replays as it was planned, times to the last digit" \
  || bad "planned config replay"
# A path longer than a flight may last is still planned and checked; flying it is refused.
awk 'BEGIN { print "pn_m,pe_m,pd_m"; for (i = 0; i < 12000; i++) printf "%.4f,%.4f,-1\n", cos(0.7 * i), sin(1.3 * i) }' \
  >"$TMP/long.csv"
"$BIN" plan --set trajectory.type=waypoints --set trajectory.waypoints_file="$TMP/long.csv" \
  --set trajectory.speed_mps=1 | grep -q "^plan: 12000 waypoints" \
  && ok "plan: 12,000 waypoints (a path longer than a flight) are planned" || bad "plan of a long path"
expect_error "fly: a path longer than a flight" "at most 1e6 logged control steps" \
  fly --out "$TMP/long" --set trajectory.type=waypoints --set trajectory.waypoints_file="$TMP/long.csv" \
  --set trajectory.speed_mps=1
expect_error "plan: not a waypoint path" "plan needs trajectory.type=waypoints" plan
expect_error "plan: segment_s and time_allocation" "is chosen by trajectory.time_allocation" \
  plan --set trajectory.type=waypoints --set trajectory.time_allocation=fastest --set "trajectory.segment_s=[1,1,1,1]"
expect_error "plan: corridor that cannot be met" "trajectory.corridor_m = 1e-09 m cannot be met" \
  plan --set trajectory.type=waypoints --set trajectory.corridor_m=1e-9
expect_error "plan: hover beyond the thrust" "which does not lift the weight" \
  plan --set trajectory.type=waypoints --set trajectory.time_allocation=fastest --set vehicle.max_speed_radps=300
expect_error "plan: a negative speed limit" "trajectory.max_speed_mps = -1" \
  plan --set trajectory.type=waypoints --set trajectory.max_speed_mps=-1

# check: peaks, exit codes, and a fix that works.
"$BIN" check >"$TMP/check.txt" && grep -q "^  feasible" "$TMP/check.txt" && grep -q "vehicle.max_tilt_deg" "$TMP/check.txt" \
  && ok "check: the paper's figure eight is feasible" || bad "check feasible"
rc=0; "$BIN" check --set trajectory.type=circle --set trajectory.radius_m=1 --set trajectory.period_s=1 \
  >"$TMP/check2.txt" || rc=$?
fix=$(sed -n "s/^  fix: --set '\(.*\)'$/\1/p" "$TMP/check2.txt")
[ "$rc" -eq 1 ] && [ -n "$fix" ] && grep -q "exceeded" "$TMP/check2.txt" \
  && "$BIN" check --set trajectory.type=circle --set trajectory.radius_m=1 --set "$fix" >/dev/null \
  && ok "check: infeasible circle, exit 1, and its fix ($fix) is feasible" || bad "check fix (rc=$rc, fix=$fix)"

# fly: outputs and determinism.
"$BIN" fly --out "$TMP/f1" >/dev/null && "$BIN" fly --out "$TMP/f2" >/dev/null
[ -s "$TMP/f1/log.csv" ] && [ -s "$TMP/f1/summary.json" ] && ok "fly writes log.csv and summary.json" || bad "fly outputs"
cmp -s "$TMP/f1/log.csv" "$TMP/f2/log.csv" && ok "same config and seed: same log" || bad "determinism"
grep -q '"rms_error_m"' "$TMP/f1/summary.json" && grep -q '"realtime_factor"' "$TMP/f1/summary.json" \
  && ok "summary.json keys" || bad "summary keys"
"$BIN" fly --config "$TMP/f1/config.yaml" --out "$TMP/f3" >/dev/null && cmp -s "$TMP/f1/log.csv" "$TMP/f3/log.csv" \
  && ok "the written config.yaml reproduces the flight" || bad "config.yaml replay"
SRC="$(cd "$(dirname "$0")/../.." && pwd)"
"$BIN" fly --config "$SRC/config/paper.yaml" --out "$TMP/f4" >/dev/null && cmp -s "$TMP/f1/log.csv" "$TMP/f4/log.csv" \
  && ok "config/paper.yaml is the default flight" || bad "config/paper.yaml differs from the defaults"
rc=0
"$BIN" fly --set trajectory.lap_s=2.5 --set simulation.force=true --set simulation.divergence_limit_m=0.5 \
  --out "$TMP/div" >/dev/null 2>"$TMP/div.err" || rc=$?
[ "$rc" -eq 3 ] && grep -q "diverged" "$TMP/div.err" && [ -s "$TMP/div/log.csv" ] \
  && ok "diverging flight: exit 3, message, partial log" || bad "diverging flight (rc=$rc)"

# A run directory is replaced whole: nothing of an earlier run stays beside a new one.
touch "$TMP/f1/old_figure.png"
"$BIN" fly --out "$TMP/f1" --set simulation.duration_s=2 --set simulation.metrics_start_s=0 >/dev/null \
  && [ ! -e "$TMP/f1/old_figure.png" ] && grep -q "duration_s: 2" "$TMP/f1/config.yaml" \
  && ok "a new run replaces the old run directory whole" || bad "runs mixed"
# SIGTERM mid-flight: no staging directory left, the previous run untouched.
cp "$TMP/f1/log.csv" "$TMP/before.csv"
"$BIN" fly --out "$TMP/f1" --set simulation.duration_s=9000 >/dev/null 2>&1 &
pid=$!
sleep 0.5
kill -TERM "$pid"; wait "$pid" 2>/dev/null
[ -z "$(find "$TMP" -maxdepth 1 -name '.f1.staging-*')" ] && cmp -s "$TMP/before.csv" "$TMP/f1/log.csv" \
  && ok "SIGTERM leaves no staging directory and the old run intact" || bad "SIGTERM cleanup"
# Times keep every digit at high control rates.
"$BIN" fly --out "$TMP/fast" --set simulation.physics_rate_hz=20000 --set simulation.control_rate_hz=20000 \
  --set simulation.duration_s=0.01 --set simulation.metrics_start_s=0 --set vehicle.attitude.rate_hz=500 >/dev/null
[ "$(tail -n +2 "$TMP/fast/log.csv" | cut -d, -f1 | sort | uniq -d | wc -l)" -eq 0 ] \
  && ok "20 kHz log: no repeated time stamps" || bad "repeated t_s at 20 kHz"

# compare
"$BIN" compare --out "$TMP/cmp" >"$TMP/cmp.txt" && grep -q lqr_no_ff "$TMP/cmp.txt" && [ -s "$TMP/cmp/compare.csv" ] \
  && [ "$(wc -l <"$TMP/cmp/compare.csv")" -eq 7 ] && grep -q '^se3,' "$TMP/cmp/compare.csv" \
  && grep -q '^pid_ff,' "$TMP/cmp/compare.csv" && ok "compare table and csv" || bad "compare"

# compare --suite aggressive: 28 flights, the issue's bounds on the attitude_rates mode, and the
# same bytes for the same seed.
"$BIN" compare --suite aggressive --out "$TMP/suite" >"$TMP/suite.txt" \
  && [ "$(wc -l <"$TMP/suite/suite.csv")" -eq 29 ] \
  && awk -F, '$3 == "flatness attitude_rates" { lim = ($2 == "ideal") ? 0.005 : 0.05;
                if ($7 > lim) bad = 1; n++ } END { exit bad || n != 4 }' "$TMP/suite/suite.csv" \
  && grep -q "flatness attitude_yaw_rate" "$TMP/suite.txt" \
  && ok "compare --suite aggressive: 28 flights, attitude_rates within the issue's bounds" \
  || bad "compare --suite aggressive"
"$BIN" compare --suite aggressive --out "$TMP/suite2" >/dev/null \
  && cmp -s "$TMP/suite/suite.csv" "$TMP/suite2/suite.csv" && ok "suite is deterministic" \
  || bad "suite determinism"
expect_error "unknown suite" "--suite = 'gentle' is not allowed: use aggressive" compare --suite gentle
expect_error "suite with --plot" "--plot does not apply to --suite" compare --suite aggressive --plot
expect_error "rates mode on the Euler cascade" "accepts only attitude_yaw_rate" fly --set controller.output=rates

# offboard and sitl: bad input named, nothing written; no autopilot answering is a clear error.
expect_error "offboard: bad address" "--connect = 'tcp://1.2.3.4:5' is not allowed" \
  offboard --connect tcp://1.2.3.4:5 --out "$TMP/ob0"
expect_error "offboard: bad baud" "--connect = 'serial:///dev/ttyS0:1234' is not allowed" \
  offboard --connect serial:///dev/ttyS0:1234 --out "$TMP/ob0"
expect_error "offboard: bad link key" "link.end = 'rtl' is not allowed: use hold or land" \
  offboard --set link.end=rtl --out "$TMP/ob0"
expect_error "offboard: nobody answers" "no heartbeat from an autopilot within link.connect_timeout_s = 0.5 s" \
  offboard --connect udpout://127.0.0.1:9 --set link.connect_timeout_s=0.5 --out "$TMP/ob0"
err=$("$BIN" offboard --connect udpout://127.0.0.1:9 --set link.connect_timeout_s=0.2 \
  --set vehicle.attitude.type=quaternion --set controller.output=attitude_rates --out "$TMP/ob0" 2>&1 >/dev/null)
grep -qF "PX4 flies an attitude setpoint without its roll and pitch rates" <<<"$err" \
  && ok "offboard: attitude_rates to PX4 warned of" || bad "offboard: no attitude_rates warning ($err)"
err=$("$BIN" offboard --connect udpout://127.0.0.1:9 --set link.connect_timeout_s=0.2 \
  --set vehicle.attitude.type=quaternion --set controller.output=rates --out "$TMP/ob0" 2>&1 >/dev/null)
! grep -qF "without its roll and pitch rates" <<<"$err" \
  && ok "offboard: rates not warned of" || bad "offboard: rates warned of ($err)"
[ ! -e "$TMP/ob0" ] && ok "offboard: nothing written when nothing was flown" || bad "offboard wrote $TMP/ob0"
expect_error "sitl: drop out of range" "--drop = 1.5 is not allowed: must be in [0, 1)" sitl --drop 1.5
expect_error "sitl: bad spawn" "--spawn = '1,2' is not allowed: give N,E,D in metres" sitl --spawn 1,2
expect_error "sitl: bad failsafe" "--failsafe = 'rtl' is not allowed: use hold or land" sitl --failsafe rtl
expect_error "sitl: bad duration" "--duration = 5000 is not allowed" sitl --duration 5000
expect_error "sitl: bad speed" "--speed = 0 is not allowed" sitl --speed 0
expect_error "sitl: an address it cannot bind" "cannot bind" sitl --listen udp://1.2.3.4:14540
expect_error "sitl: a bad --listen is named as --listen, as given" "--listen = 'udpin://nowhere:99999' is not allowed" \
  sitl --listen udpin://nowhere:99999
expect_error "sitl: a listen URL of no known scheme is named as --listen" "--listen = 'tcp://1.2.3.4:5' is not allowed" \
  sitl --listen tcp://1.2.3.4:5
expect_error "sitl: a partner that is not a destination" "--partner = 'udpin://0.0.0.0:5' is not allowed: use udpout://HOST:PORT" \
  sitl --partner udpin://0.0.0.0:5
expect_error "sitl: --spawn with four values" "--spawn = '1,2,3,4' is not allowed" sitl --spawn 1,2,3,4
expect_error "sitl: an autopilot of no known name" "--autopilot = 'betaflight' is not allowed: use px4, ardupilot" \
  sitl --autopilot betaflight
expect_error "sitl: PX4's failsafe asked of ArduPilot" "--failsafe is not allowed with --autopilot ardupilot" \
  sitl --autopilot ardupilot --failsafe land
expect_error "sitl: ArduPilot's GUID_OPTIONS asked of PX4" "--guid-options is not allowed with --autopilot px4" \
  sitl --guid-options 8
expect_error "offboard: a thrust curve for ArduPilot" "link.thrust.curve_factor = 0.65 is not allowed: must be 0 with autopilot = ardupilot" \
  offboard --set link.autopilot=ardupilot --set link.thrust.curve_factor=0.65
# Motion capture: its keys and the sitl's VRPN options, named with what is allowed.
expect_error "offboard: a mocap source of no known kind" \
  "link.mocap.source = 'tcp://1.2.3.4' is not allowed: use none, vrpn://TRACKER@HOST[:PORT] or udpin://HOST:PORT" \
  offboard --set link.mocap.source=tcp://1.2.3.4 --out "$TMP/ob0"
expect_error "offboard: a VRPN host that is not an address" \
  "link.mocap.source = 'vrpn://quad@vicon.local' is not allowed: use vrpn://TRACKER@HOST[:PORT]" \
  offboard --set link.mocap.source=vrpn://quad@vicon.local --set link.connect_timeout_s=0.2 --out "$TMP/ob0"
expect_error "offboard: a mocap frame of no known name" "link.mocap.frame" \
  offboard --set link.mocap.frame=x_up --out "$TMP/ob0"
expect_error "offboard: a negative mocap latency" "link.mocap.latency_s = -0.01 is not allowed: must be in [0, 0.5] s" \
  offboard --set link.mocap.latency_s=-0.01 --out "$TMP/ob0"
expect_error "sitl: a VRPN frame of no known name" "--vrpn-frame = 'x_up' is not allowed: use z_up, y_up, enu, ned" \
  sitl --vrpn-frame x_up
expect_error "sitl: a VRPN port out of range" "--vrpn = 70000 is not allowed" sitl --vrpn 70000
expect_error "sitl: a VRPN tracker name with a space" "--vrpn-tracker = 'my quad' is not allowed" \
  sitl --vrpn-tracker "my quad"
expect_error "sitl: an estimate of no known kind" "--estimate = 'ekf3' is not allowed: use exact or gps" \
  sitl --estimate ekf3
expect_error "sitl: EKF2_EV_CTRL beyond its four bits" "ev_ctrl = 16 is not allowed: bits 0-3" sitl --ev-ctrl 16
# Finding 8 of issue 21: at its duration the sitl said the vehicle's state was no longer finite.
out=$("$BIN" sitl --listen udpin://127.0.0.1:0 --partner none --duration 0.5 --speed 10 2>&1)
if grep -qF "simulation ended: its duration flown" <<<"$out" && ! grep -q "finite" <<<"$out"; then
  ok "sitl: its end at --duration said as such"; else bad "sitl at its duration: $out"; fi
# Two programs on one port: the second is refused (no SO_REUSEADDR sharing the datagrams).
port=$(python3 -c 'import socket; s=socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
"$BIN" sitl --listen "udpin://127.0.0.1:$port" --partner none --duration 3 --speed 1 >/dev/null 2>&1 &
first=$!
sleep 0.5
expect_error "sitl: a port another sitl has" "cannot bind: Address already in use (another program" \
  sitl --listen "udpin://127.0.0.1:$port" --partner none --duration 1
expect_error "offboard: a port a sitl has" "cannot bind: Address already in use" \
  offboard --connect "udpin://127.0.0.1:$port" --set link.connect_timeout_s=0.5 --out "$TMP/ob0"
kill "$first" 2>/dev/null; wait "$first" 2>/dev/null

# plan --plot: the course's figures before it is flown; plan.json marks the inserted points.
"$BIN" plan --config "$SRC/config/race_room.yaml" --out "$TMP/planfig" --plot >/dev/null 2>&1 \
  && [ -s "$TMP/planfig/plan_top_view.png" ] && [ -s "$TMP/planfig/plan_path_3d.png" ] \
  && [ -s "$TMP/planfig/plan_profile.png" ] \
  && /usr/bin/python3 -c "import json,sys; j=json.load(open('$TMP/planfig/plan.json')); \
       sys.exit(0 if (sum(j['inserted']), len(j['inserted']), j['corridor_m']) == (6, 14, 0.3) else 1)" \
  && head -1 "$TMP/planfig/plan.csv" | grep -q ",rotor4_radps$" \
  && ok "plan --plot: three figures; 6 of 14 points inserted for the 0.3 m corridor; rotor speeds" \
  || bad "plan --plot"
expect_error "plan --plot needs --out" "plan --plot: give --out DIR for the figures" plan \
  --config "$SRC/config/race_room.yaml" --plot

# compare says what each controller flew: the interface (the baselines cannot give body rates)
# and the gains (the PID's default tuning is the hexacopter's).
out=$("$BIN" compare --config "$SRC/config/race_room.yaml" --set simulation.duration_s=3 --out "$TMP/cmp" 2>&1)
grep -q "^  flatness .* rates$" <<<"$out" && grep -q "^  pid .* attitude_yaw_rate$" <<<"$out" \
  && grep -q "controller.output is rates; pid, pid_ff, se3, small_angle flew attitude and yaw rate instead" <<<"$out" \
  && grep -q "kp \[18.75, 18.75, 18.75\].*the default tuning" <<<"$out" \
  && grep -q '"interface": "attitude_yaw_rate"' "$TMP/cmp/compare.json" \
  && ok "compare: each controller's interface and gains" || bad "compare interface: $out"

# campaign: the same spec gives the same bytes, on 1 and 2 threads; --replay I repeats row I.
cat >"$TMP/camp.yaml" <<'YAML'
set: [simulation.duration_s=4, simulation.metrics_start_s=1]
flights: 6
seed: 11
controllers: [flatness, pid]
parameters:
  vehicle.mass_kg: {dist: uniform, low: 0.8, high: 1.2, scale_base: true}
  environment.wind.mean_ned_mps: {dist: normal, mean: [0, 0, 0], std: [1, 1, 0]}
YAML
"$BIN" campaign "$TMP/camp.yaml" --threads 1 --out "$TMP/c1" >/dev/null 2>&1 \
  && "$BIN" campaign "$TMP/camp.yaml" --threads 2 --out "$TMP/c2" >/dev/null 2>&1 \
  && cmp -s "$TMP/c1/flights.csv" "$TMP/c2/flights.csv" \
  && [ "$(wc -l <"$TMP/c1/flights.csv")" -eq 13 ] \
  && ok "campaign: 12 rows, the same bytes on 1 and 2 threads" || bad "campaign determinism"
"$BIN" campaign "$TMP/camp.yaml" --replay 4 --controller pid --out "$TMP/r4" >/dev/null \
  && row=$(awk -F, '$1 == 4 && $2 == "pid" { print $12 }' "$TMP/c1/flights.csv") \
  && /usr/bin/python3 -c "import json,sys; s=json.load(open('$TMP/r4/summary.json')); \
       sys.exit(0 if repr(s['rms_error_m']['3d']) == repr(float('$row')) else 1)" \
  && grep -q "type: pid" "$TMP/r4/config.yaml" \
  && ok "campaign --replay 4 repeats row 4 exactly" || bad "campaign replay (row $row)"
# Run again into its own --out: replaced whole (it was refused: "holds 'flights.csv'"), the
# directory's mode from the umask (mkdtemp's 0700 before), a killed run's staging folder removed.
mkdir "$TMP/.c1.staging-killed" && touch -d '1 min ago' "$TMP/.c1.staging-killed"
(umask 022 && "$BIN" campaign "$TMP/camp.yaml" --threads 2 --out "$TMP/c1" >/dev/null 2>&1) \
  && cmp -s "$TMP/c1/flights.csv" "$TMP/c2/flights.csv" \
  && [ "$(stat -c %a "$TMP/c1")" = 755 ] && [ ! -e "$TMP/.c1.staging-killed" ] \
  && ok "campaign: run again into its own --out, 0755, a stale staging folder removed" \
  || bad "campaign rerun into its --out ($(stat -c %a "$TMP/c1"))"
"$BIN" campaign "$TMP/camp.yaml" --replay 4 --controller pid --out "$TMP/r4p" --plot >/dev/null 2>&1 \
  && [ -s "$TMP/r4p/fig6_errors.png" ] && [ -s "$TMP/r4p/top_view.png" ] \
  && ok "campaign --replay --plot draws the flight's figures" || bad "campaign --replay --plot"
expect_error "campaign: replay out of range" "--replay = 6 is not allowed: the campaign has flights 0 to 5" \
  campaign "$TMP/camp.yaml" --replay 6 --out "$TMP/r6"
printf 'parameters:\n  vehicle.mass_kg: {dist: uniform, low: 2, high: 1}\n' >"$TMP/bad.yaml"
expect_error "campaign: low > high" "low = '2' is not allowed: must be <= high (1)" \
  campaign "$TMP/bad.yaml" --out "$TMP/cb"
[ ! -e "$TMP/cb" ] && ok "campaign: nothing written for a bad spec" || bad "campaign wrote $TMP/cb"

# identify: the log of a flight with a known drag and mass error gives its keys back; a log
# without its columns, or no believed mass, is refused by name.
"$BIN" fly --out "$TMP/idf" --set vehicle.preset=racer_5in --set vehicle.attitude.type=quaternion \
  --set scenario=ideal --set controller.output=attitude_rates --set trajectory.alpha_m=4 \
  --set trajectory.beta_m=4 --set trajectory.gamma_m=1.5 --set trajectory.lap_s=8 \
  --set simulation.duration_s=30 --set environment.drag.enabled=true \
  --set "environment.drag.rotor_drag_b_Nspm=[0.15, 0.12, 0.05]" \
  --set environment.mismatch.mass_fraction=-0.0909091 >/dev/null
out=$("$BIN" identify "$TMP/idf/log.csv" --config "$TMP/idf/config.yaml")
grep -q -- "--set vehicle.mass_kg=0.8$" <<<"$out" \
  && grep -q -- "--set controller.disturbance.thrust_lag_s=0.02$" <<<"$out" \
  && grep -q -- "--set controller.drag_compensation_b_per_s=\[0.18" <<<"$out" \
  && ok "identify: mass, lag and drag of a flown log" || bad "identify: $out"
expect_error "identify: a log without its columns" "no column 't_s'" \
  identify "$TMP/idf/config.yaml" --mass-kg 1
expect_error "identify: no believed mass" "--config (the run's config.yaml) or --mass-kg" \
  identify "$TMP/idf/log.csv"
# The same flight as a PX4 log's topics (ulog2csv's files and names; thrust normalised by the
# racer's largest thrust, read back with --config): the same keys.
max_thrust=$("$BIN" config --config "$TMP/idf/config.yaml" | awk '/^  max_speed_radps:/ {w=$2}
  /^  kf_N_per_radps2:/ {k=$2} /^  rotors:/ {n=0} /spin:/ {n++} END {printf "%.9g", n*k*w*w}')
python3 - "$TMP/idf/log.csv" "$TMP/idf/px4" "$max_thrust" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
out, tmax = sys.argv[2], float(sys.argv[3])
def quat(r, p, y):
    cr, sr, cp, sp, cy, sy = (math.cos(r / 2), math.sin(r / 2), math.cos(p / 2), math.sin(p / 2),
                              math.cos(y / 2), math.sin(y / 2))
    return (cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy)
files = {t: open(f"{out}_{t}_0.csv", "w") for t in ("vehicle_local_position", "vehicle_attitude",
                                                   "vehicle_thrust_setpoint", "vehicle_attitude_setpoint")}
files["vehicle_local_position"].write("timestamp,vx,vy,vz\n")
files["vehicle_attitude"].write("timestamp,q[0],q[1],q[2],q[3]\n")
files["vehicle_thrust_setpoint"].write("timestamp,xyz[0],xyz[1],xyz[2]\n")
files["vehicle_attitude_setpoint"].write("timestamp,q_d[0],q_d[1],q_d[2],q_d[3]\n")
for r in rows:
    us = round(float(r["t_s"]) * 1e6) + 1000000
    files["vehicle_local_position"].write(f"{us},{r['vn_mps']},{r['ve_mps']},{r['vd_mps']}\n")
    q = quat(float(r["roll_rad"]), float(r["pitch_rad"]), float(r["psi_rad"]))
    files["vehicle_attitude"].write(f"{us}," + ",".join(repr(x) for x in q) + "\n")
    files["vehicle_thrust_setpoint"].write(f"{us},0,0,{-float(r['thrust_cmd_N']) / tmax!r}\n")
    q = quat(float(r["roll_cmd_rad"]), float(r["pitch_cmd_rad"]), float(r["psi_rad"]))
    files["vehicle_attitude_setpoint"].write(f"{us}," + ",".join(repr(x) for x in q) + "\n")
PY
out=$("$BIN" identify "$TMP/idf/px4" --px4 --config "$TMP/idf/config.yaml")
grep -q -- "--set vehicle.mass_kg=0.8$" <<<"$out" \
  && grep -q -- "--set controller.disturbance.thrust_lag_s=0.02$" <<<"$out" \
  && grep -q -- "--set controller.drag_compensation_b_per_s=\[0.18" <<<"$out" \
  && ok "identify --px4: the same keys from ulog2csv's topics" || bad "identify --px4 ($max_thrust N): $out"
expect_error "identify --px4: without the largest thrust" "needs --max-thrust-N" \
  identify "$TMP/idf/px4" --px4 --mass-kg 0.727
expect_error "identify --px4: a topic missing" "nope_vehicle_local_position_0.csv" \
  identify "$TMP/idf/nope" --px4 --mass-kg 0.727 --max-thrust-N 40
"$BIN" fly --out "$TMP/idf2" --set trajectory.type=hover --set simulation.duration_s=5 >/dev/null
expect_error "identify: a hover excites no drag" "does not excite" \
  identify "$TMP/idf2/log.csv" --mass-kg 1.5

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
