#!/bin/sh
# /init of the VM test's initramfs (tests/vm/run-vm-test.sh builds it): load the CAN modules,
# create vcan0 (CAN FD MTU 72, for the SocketCAN unit test), vcan1 and vcan2 (classical, MTU
# 16), run the unit test, then the CiA 301/402 network of /models/irb140-bus.yaml over them
# (its buses A, B, C on vcan0, vcan1, vcan2): irb140-plant's six drives and irb140-rt as master
# in lockstep, candump recording all three; print VMRESULT lines on the console (ttyS0), send
# the gzipped candump log over the second serial port (ttyS1) and power off.
export PATH=/opt/bin:/bin:/sbin:/usr/bin:/usr/sbin
export LD_LIBRARY_PATH=/lib/x86_64-linux-gnu:/usr/lib/x86_64-linux-gnu
/bin/busybox --install -s
mkdir -p /proc /sys /dev /tmp /run
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev
mount -t tmpfs tmpfs /tmp
. /etc/vm.conf
read boot_s _ < /proc/uptime
echo "VMRESULT boot uptime_s=$boot_s kernel=$(uname -r) cpus=$(nproc)"

result() { echo "VMRESULT $*"; }
finish() { sync; echo "VMRESULT done"; poweroff -f; sleep 10; }

# Modules in dependency order (the host resolved it with modinfo -F depends).
for m in $VM_MODULES; do
  if ! insmod "/modules/$m.ko" 2>/tmp/insmod.err; then
    result "modules fail=$m $(cat /tmp/insmod.err)"; finish
  fi
done
result "modules ok=$(echo $VM_MODULES | tr ' ' ',')"

ip link set lo up
ip link set lo multicast on
ip route add 239.0.0.0/8 dev lo
mtus=""
for i in 0 1 2; do
  mtu=16; [ $i -eq 0 ] && mtu=72
  if ! /opt/bin/ip link add dev vcan$i type vcan || ! /opt/bin/ip link set vcan$i mtu $mtu up; then
    result "vcan fail=vcan$i"; finish
  fi
  mtus="$mtus${mtus:+,}$(cat /sys/class/net/vcan$i/mtu)"
done
result "vcan ok mtu=$mtus"

# The SocketCAN unit test: must pass all its (3) tests, none skipped (exit 77 = no vcan0).
/opt/bin/test_can_socketcan >/tmp/unit.log 2>&1
unit_rc=$?
sed 's/^/unit: /' /tmp/unit.log
if [ $unit_rc -eq 0 ] && grep -q 'PASSED.*\] 3 test' /tmp/unit.log && ! grep -q SKIP /tmp/unit.log; then
  result "socketcan_test=PASS"
else
  result "socketcan_test=FAIL rc=$unit_rc"
fi

# The CANopen network over SocketCAN in lockstep, candump recording every CAN interface.
bus=vcan0,vcan1,vcan2
sysctl -qw net.core.rmem_max=33554432
mkdir -p /tmp/cd
(cd /tmp/cd && exec candump -l -r 33554432 any) &
cd_pid=$!
sleep 1
read t0 _ < /proc/uptime
# (the drives time the master's heartbeat on the wall clock: 20 cycles take some 170 ms in TCG,
# with the host's load more than the default floor of 250 ms)
/opt/bin/irb140-plant --bus-file /models/irb140-bus.yaml --bus $bus --lockstep --heartbeat-floor 5000 \
  -m /models/irb140.yaml -d /models/irb140-drives.yaml >/tmp/plant.log 2>&1 &
plant_pid=$!
sleep 1
/opt/bin/irb140-rt --bus-file /models/irb140-bus.yaml --bus $bus --lockstep --start --exit-when-done \
  --priority 0 -q --lcm 'udpm://239.255.76.67:8200?ttl=0' $VM_RT_ARGS >/tmp/rt.log 2>&1
rt_rc=$?
read t1 _ < /proc/uptime
kill -TERM $plant_pid; wait $plant_pid
sleep 1
kill -TERM $cd_pid; wait $cd_pid
sed 's/^/rt: /' /tmp/rt.log
sed 's/^/plant: /' /tmp/plant.log
max_um=$(sed -n 's/^max TCP position error over the program: \([0-9.]*\) um$/\1/p' /tmp/rt.log)
cycles=$(sed -n 's/^Loop statistics over .* (\([0-9]*\) cycles.*/\1/p' /tmp/rt.log)
completed=0; grep -q 'program completed' /tmp/rt.log && completed=1
fault=0; grep -q 'FAULT' /tmp/rt.log && fault=1
result "run rc=$rt_rc max_um=${max_um:-none} fault=$fault completed=$completed cycles=${cycles:-0} t0=$t0 t1=$t1"

log=$(ls /tmp/cd/candump-*.log 2>/dev/null | head -n 1)
if [ -z "$log" ]; then result "candump fail=nolog"; finish; fi
frames=$(wc -l < "$log")
gzip -c "$log" > /tmp/candump.log.gz
bytes=$(wc -c < /tmp/candump.log.gz)
md5=$(md5sum /tmp/candump.log.gz | cut -d' ' -f1)
stty -F /dev/ttyS1 raw -echo 115200 2>/dev/null
cat /tmp/candump.log.gz > /dev/ttyS1
result "candump frames=$frames gz_bytes=$bytes md5=$md5"
finish
