#!/usr/bin/env bash
# The README's first command: installs what is missing, builds, simulates a 30 s urban drive
# with traffic as an HDL-64E sees it (saloam-sim's built-in default: a pcap, its label sidecar
# and the ground truth), runs saloamd on it as on the vehicle (the capture replayed at its own
# pace, the live status on the terminal), receives the poses it publishes over UDP
# (saloam-listen), and ends with the evaluation against the ground truth (saloam-eval: the
# table and a plot). Needs no third-party data. Everything lands in out/demo/.
#
# Environment: DEMO_RATE (capture | max | a factor; default capture), DEMO_PORT (UDP pose port,
# status on the next one; default 5600), DEMO_RESIMULATE=1 (simulate again even if the drive exists).
set -euo pipefail
cd "$(dirname "$0")/.."

rate=${DEMO_RATE:-capture}
pose_port=${DEMO_PORT:-5600}
status_port=$((pose_port + 1))
out=out/demo
bin=build/bin

tools/install-deps.sh
echo "demo: building saloamd, saloam-sim, saloam-listen, saloam-eval (release, build/)"
tools/build.sh Release saloamd saloam-sim saloam-listen saloam-eval
mkdir -p "$out"

if [ ! -f "$out/drive.pcap" ] || [ -n "${DEMO_RESIMULATE:-}" ] || [ "$bin/saloam-sim" -nt "$out/drive.pcap" ]; then
  echo "demo: simulating the drive (saloam-sim, 30 s urban with traffic)"
  "$bin/saloam-sim" --output "$out/drive.pcap" --preview "$out/scan.png" --map "$out/map.png" --quiet
fi

# The daemon's config for this machine: the shipped defaults, without a CAN bus (a vehicle has
# can0; here it would only be reported missing), every status report on the terminal.
cat > "$out/saloamd.yaml" <<EOF
can:
  enabled: false
udp:
  destination: "127.0.0.1"
  pose_port: $pose_port
  status_port: $status_port
status:
  log_every_reports: 1
EOF

listen_pid=""
cleanup() { [ -n "$listen_pid" ] && kill "$listen_pid" 2>/dev/null || true; }
trap cleanup EXIT
"$bin/saloam-listen" --udp "$pose_port" --status-port "$status_port" --bind 127.0.0.1 --quiet \
  --tum "$out/estimate.tum" > "$out/listen.txt" 2> "$out/listen.err" &
listen_pid=$!
for _ in $(seq 200); do grep -q '^listening:' "$out/listen.txt" 2>/dev/null && break; sleep 0.05; done
grep -q '^listening:' "$out/listen.txt" || { echo "demo: saloam-listen did not start:"; cat "$out/listen.err"; exit 1; }

echo "demo: saloamd --pcap $out/drive.pcap --rate $rate --labels $out/drive.labels (log: $out/saloamd.log)"
# The status lines as they come (the full log is kept).
"$bin/saloamd" --config "$out/saloamd.yaml" --pcap "$out/drive.pcap" --rate "$rate" --labels "$out/drive.labels" \
  2>&1 | tee "$out/saloamd.log" | grep --line-buffered -E ' (warning|error|critical) |status:|ready:|stopping:|stopped in' |
  sed -u -E 's/^[0-9-]+ ([0-9:.]+) /\1 /'
daemon_status=${PIPESTATUS[0]}
sleep 0.3  # the last datagrams
kill -INT "$listen_pid" && wait "$listen_pid" || true
listen_pid=""
[ "$daemon_status" -eq 0 ] || { echo "demo: saloamd failed (exit $daemon_status), see $out/saloamd.log"; exit 1; }
echo "demo: saloam-listen: $(grep '^summary:' "$out/listen.txt")"

echo "demo: evaluating $out/estimate.tum against the ground truth $out/drive.gt_tum.txt"
# Both trajectories start at the identity (world = the LiDAR at the first scan): no alignment
# (an SE(3) fit of a nearly straight path cannot fix the roll about it).
"$bin/saloam-eval" --ref "$out/drive.gt_tum.txt" --est "$out/estimate.tum" --align none --plot "$out/trajectory.png"
echo "demo: outputs in $out/: trajectory.png (estimate vs ground truth), estimate.tum (the poses received over"
echo "      UDP), saloamd.log, drive.pcap + drive.labels + drive.gt_tum.txt (the simulated drive), scan.png, map.png"
