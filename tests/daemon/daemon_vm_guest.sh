# Guest script of test_saloamd_vm (busybox sh, /init of tests/vm/init.sh, vcan0 classic and vcan1
# FD up). saloamd replays /data/capture.pcap twice, CAN to vcan0 (classic) then vcan1 (FD), UDP
# to saloam-listen (pose datagrams, CRC and sequence, a TUM file) and udp_tap (the JSON lines:
# every pose field) on loopback, while candump -L records both buses. Everything goes to /out.
set -u
ip link set lo up || { echo "lo up failed"; exit 20; }
echo 8388608 > /proc/sys/net/core/rmem_max
. /guest_lib.sh
start_candumps || exit 21

# Waits until FILE contains TEXT (at most 20 s).
wait_for() {
  tries=0
  until grep -q "$2" "$1" 2>/dev/null; do
    tries=$((tries + 1))
    [ "$tries" -gt 400 ] && { echo "timed out waiting for '$2' in $1"; cat "$1"; return 1; }
    sleep 0.05
  done
}

rc=0
for run in classic fd; do
  /usr/local/bin/saloam-listen --udp 5600 --status-port 5601 --bind 127.0.0.1 --quiet --tum /out/udp-$run.tum \
    > /out/listen-$run.txt 2>&1 &
  listen=$!
  /usr/local/bin/udp_tap 5602 /out/json-$run.jsonl > /out/tap-$run.txt 2>&1 &
  tap=$!
  wait_for /out/listen-$run.txt listening: && wait_for /out/tap-$run.txt "udp_tap ready" || exit 22
  /usr/local/bin/saloamd --config /data/$run.yaml --pcap /data/capture.pcap --rate max --labels none \
    > /out/saloamd-$run.log 2>&1
  status=$?
  echo "saloamd ($run) exit status $status"
  [ "$status" -eq 0 ] || rc=23
  sleep 0.3  # the last datagrams
  kill -INT "$listen"
  kill -TERM "$tap"
  wait "$listen" "$tap"
  grep -E "summary|stopped in|CAN " /out/saloamd-$run.log /out/listen-$run.txt | tail -4
done

# candump stops at SIGTERM without draining: wait until it logged every frame saloamd sent
# ("CAN open (N sent" in the final status line of each run).
sent0=$(grep -o 'CAN open ([0-9]* sent' /out/saloamd-classic.log | tail -1 | grep -o '[0-9]*')
sent1=$(grep -o 'CAN open ([0-9]* sent' /out/saloamd-fd.log | tail -1 | grep -o '[0-9]*')
echo "saloamd sent ${sent0:-?} classic and ${sent1:-?} FD frames"
tries=0
while [ "$(wc -l < /tmp/vcan0.log)" -lt "${sent0:-0}" ] || [ "$(wc -l < /tmp/vcan1.log)" -lt "${sent1:-0}" ]; do
  tries=$((tries + 1))
  [ "$tries" -gt 400 ] && { echo "candump logged fewer frames than were sent"; rc=24; break; }
  sleep 0.05
done
kill "$dump0" "$dump1"
wait
cp /tmp/vcan0.log /tmp/vcan1.log /out/ || rc=25
echo "vcan0.log: $(wc -l < /out/vcan0.log) frames, vcan1.log: $(wc -l < /out/vcan1.log) frames"
exit "$rc"
