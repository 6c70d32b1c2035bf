# Shell functions for the guest scripts (busybox sh), copied to /guest_lib.sh by vm-run.sh.

# Starts candump -L on vcan0 and vcan1 into /tmp/vcan0.log and /tmp/vcan1.log (4 MiB receive
# buffer each: raise net.core.rmem_max first) and waits until both are bound: rcvlist_all has a
# real entry line for the interface (VCAN-QEMU.md trap 1: "(vcan0: no entry)" is always there).
# Sets dump0 and dump1 to their pids; returns 1 if they did not bind within 20 s.
start_candumps() {
  candump -L -r 4194304 vcan0 > /tmp/vcan0.log &
  dump0=$!
  candump -L -r 4194304 vcan1 > /tmp/vcan1.log &
  dump1=$!
  tries=0
  while [ "$(grep -cE '^ +vcan[01] +[0-9a-fA-F]+ ' /proc/net/can/rcvlist_all)" -lt 2 ]; do
    tries=$((tries + 1))
    [ "$tries" -gt 400 ] && { echo "candump did not bind"; cat /proc/net/can/rcvlist_all; return 1; }
    sleep 0.05
  done
  echo "candump ready on vcan0 and vcan1"
}
