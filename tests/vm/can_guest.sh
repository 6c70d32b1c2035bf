# Guest script of test_can_vm (busybox sh, run by /init of tests/vm/init.sh with vcan0 and
# vcan1 up): candump records vcan0 and vcan1 while can_vm_guest publishes. vcan2 and vcan3
# hold frames in qdiscs so that the send buffer (vcan2: tbf keeps the frames charged to the
# socket; netem would orphan them) or the qdisc (vcan3: netem, at most 5 frames) fills.
ip link add dev vcan2 type vcan && ip link set up vcan2 &&
  /usr/local/bin/tc qdisc add dev vcan2 root tbf rate 1kbit burst 32 limit 100000 || { echo "vcan2 tbf set-up failed"; exit 10; }
ip link add dev vcan3 type vcan && ip link set up vcan3 &&
  /usr/local/bin/tc qdisc add dev vcan3 root netem delay 30s limit 5 || { echo "vcan3 netem set-up failed"; exit 11; }

# can_vm_guest sends its 280 classic frames in one burst; a 16-byte CAN skb costs about 768
# bytes of receive buffer, so the default 208 KiB holds about 277 of them while candump waits
# for the CPU: give candump 4 MiB.
echo 4194304 > /proc/sys/net/core/rmem_max
. /guest_lib.sh
start_candumps || exit 12

/usr/local/bin/can_vm_guest --gtest_color=no
rc=$?
# candump stops at SIGTERM without draining its socket: wait until it has logged every frame
# the guest program sent (SALOAM_VCAN0_FRAMES / SALOAM_VCAN1_FRAMES from the host), at most 20 s.
tries=0
while [ "$(wc -l < /tmp/vcan0.log)" -lt "${SALOAM_VCAN0_FRAMES:-0}" ] ||
      [ "$(wc -l < /tmp/vcan1.log)" -lt "${SALOAM_VCAN1_FRAMES:-0}" ]; do
  tries=$((tries + 1))
  [ "$tries" -gt 400 ] && { echo "candump logged fewer frames than were sent"; rc=14; break; }
  sleep 0.05
done
kill "$dump0" "$dump1"
wait
cp /tmp/vcan0.log /tmp/vcan1.log /out/ || rc=13
echo "vcan0.log: $(wc -l < /out/vcan0.log) frames, vcan1.log: $(wc -l < /out/vcan1.log) frames"
exit "$rc"
