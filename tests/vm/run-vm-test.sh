#!/usr/bin/env bash
# The whole loop over real kernel SocketCAN (vcan) in a VM (docs/reliability.md).
# Usage: run-vm-test.sh BUILD SOURCE [MOVES]
#   MOVES: run the first MOVES moves of trajectories/thesis.yaml (default: all, 18 s simulated,
#   3.5-4 min in the VM)
# Debian's linux-image-amd64 is downloaded with apt-get download and unpacked (not installed)
# into BUILD/vm-cache (reused); an initramfs with busybox, ip, can-utils, the project's
# binaries and their shared libraries boots in qemu-system-x86_64 -accel tcg. Inside
# (tests/vm/init.sh): the CAN modules, vcan0-2, test_can_socketcan, then the CiA 301/402
# network of models/irb140-bus.yaml (buses A, B, C on vcan0, vcan1, vcan2): irb140-plant's six
# drives and irb140-rt --bus-file as master, in lockstep, with candump -l on all three. On the
# host: the VMRESULT lines are checked, and the candump log against the bus file and the DBC
# irb140-dbc-gen makes of it (tests/vm/check_candump.py, cantools and PyYAML from BUILD/venv):
# boot (NMT, boot-ups, SDOs with the file's values), SYNCs, PDOs, heartbeats, no EMCY.
# Exit 0: PASS; 77: skipped (no qemu, or no kernel package to be had); anything else: FAIL.
# VM_TIMEOUT (default 600 s) and VM_MAX_UM (3.3, the CST lockstep bound) override the limits.
set -u
build=$(cd "${1:?usage: run-vm-test.sh BUILD SOURCE [MOVES]}" && pwd)
source=$(cd "${2:?usage: run-vm-test.sh BUILD SOURCE [MOVES]}" && pwd)
moves=${3:-all}
max_um=${VM_MAX_UM:-3.3}
vm_timeout=${VM_TIMEOUT:-600}
here="$source/tests/vm"

fail() { echo "FAIL: $*"; exit 1; }
skip() { echo "SKIP: $*"; exit 77; }

qemu=$(command -v qemu-system-x86_64) || skip "qemu-system-x86_64 not installed (Debian: qemu-system-x86)"
for t in busybox candump cpio gzip ldd modinfo dpkg-deb apt-get; do
  command -v "$t" >/dev/null || fail "$t not found (scripts/deps/fuzz.txt lists the packages)"
done
[[ -x /sbin/ip || -x /usr/sbin/ip || -x /bin/ip ]] || fail "iproute2's ip not found"
ip_bin=$(PATH=/usr/sbin:/sbin:$PATH command -v ip)
busybox_bin=$(command -v busybox)
! ldd "$busybox_bin" >/dev/null 2>&1 || fail "$busybox_bin is not static (install busybox-static)"
for b in plant_ode/irb140-plant rt/irb140-rt tests/test_can_socketcan tools/dbc/irb140-dbc-gen; do
  [[ -x "$build/$b" ]] || fail "$build/$b not built"
done

# --- the kernel package, downloaded once into the cache ---
cache="$build/vm-cache"
mkdir -p "$cache"
exec 9>"$cache/.lock"
flock 9
if ! ls "$cache"/root/boot/vmlinuz-* >/dev/null 2>&1; then
  rm -rf "$cache/debs" "$cache/root"
  mkdir -p "$cache/debs"
  pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image/{print $2; exit}')
  [[ -n "$pkg" ]] || skip "apt-cache knows no linux-image-amd64 (run apt-get update)"
  if ! (cd "$cache/debs" && apt-get download linux-image-amd64 "$pkg") >"$cache/download.log" 2>&1; then
    cat "$cache/download.log"
    skip "cannot download the kernel package $pkg (no network?)"
  fi
  mkdir -p "$cache/root"
  dpkg-deb -x "$cache/debs/${pkg}"_*.deb "$cache/root" || fail "cannot unpack $pkg"
fi
flock -u 9
vmlinuz=$(ls "$cache"/root/boot/vmlinuz-* | head -n 1)
kver=${vmlinuz##*/vmlinuz-}
moddir="$cache/root/lib/modules/$kver/kernel"
[[ -d "$moddir" ]] || fail "no modules for $kver in the package"

# --- the initramfs ---
work="$build/vm-work"
rm -rf "$work"
mkdir -p "$work/root"
root="$work/root"
mkdir -p "$root"/{bin,sbin,usr/bin,usr/sbin,opt/bin,modules,models,etc,proc,sys,dev,tmp}
cp "$busybox_bin" "$root/bin/busybox"
ln -s busybox "$root/bin/sh"
cp "$here/init.sh" "$root/init"
chmod 755 "$root/init"

# Copy a binary and the shared libraries it needs (at the paths ldd names, and the loader).
add_bin() {
  cp -L "$1" "$root/opt/bin/" || fail "cannot copy $1"
  local lib
  for lib in $(ldd "$1" | awk '/=> \//{print $3} /^\t\//{print $1}'); do
    [[ -e "$root$lib" ]] && continue
    mkdir -p "$root$(dirname "$lib")"
    cp -L "$lib" "$root$lib" || fail "cannot copy $lib"
  done
}
for b in "$build/plant_ode/irb140-plant" "$build/rt/irb140-rt" "$build/tests/test_can_socketcan" \
  "$ip_bin" "$(command -v candump)" "$(command -v cansend)"; do
  add_bin "$b"
done
cp "$source/models/irb140.yaml" "$source/models/irb140-drives.yaml" "$source/models/irb140-bus.yaml" "$root/models/"

# Modules: vcan and can-raw with what they depend on (modinfo), dependencies first.
declare -A modfile=()
for m in net/can/can net/can/can-raw drivers/net/can/vcan drivers/net/can/dev/can-dev; do
  f=$(ls "$moddir/$m".ko* 2>/dev/null | head -n 1)
  [[ -n "$f" ]] || fail "module $m not in the kernel package"
  modfile[$(basename "$m")]=$f
done
order=()
add_mod() {
  local m=$1 d
  [[ " ${order[*]} " == *" $m "* ]] && return
  [[ -n "${modfile[$m]:-}" ]] || fail "module dependency $m not known"
  for d in $(modinfo -F depends "${modfile[$m]}" | tr ',' ' '); do add_mod "$d"; done
  order+=("$m")
}
add_mod vcan
add_mod can-raw
for m in "${order[@]}"; do
  f=${modfile[$m]}
  case $f in
    *.ko.xz) xz -dc "$f" >"$root/modules/$m.ko" ;;
    *.ko.zst) zstd -qdc "$f" >"$root/modules/$m.ko" ;;
    *.ko.gz) gzip -dc "$f" >"$root/modules/$m.ko" ;;
    *) cp "$f" "$root/modules/$m.ko" ;;
  esac || fail "cannot decompress $f"
done

rt_args=""
if [[ "$moves" != all ]]; then
  # The thesis program cut to its first MOVES moves.
  awk -v n="$moves" '/^moves:/{m=1; print; next} m && /^  - /{if (++k > n) next} {print}' \
    "$source/trajectories/thesis.yaml" >"$root/models/program.yaml"
  sed -i 's/^name: .*/name: thesis trajectory, first '"$moves"' moves/' "$root/models/program.yaml"
  rt_args="--program /models/program.yaml"
fi
cat >"$root/etc/vm.conf" <<CONF
VM_MODULES="${order[*]}"
VM_RT_ARGS="$rt_args"
CONF
(cd "$root" && find . | LC_ALL=C sort | cpio -o -H newc --quiet | gzip -1) >"$work/initrd.gz" \
  || fail "cannot build the initramfs"
echo "kernel $kver, modules ${order[*]}, initramfs $(( $(stat -c %s "$work/initrd.gz") / 1024 )) KiB, program: ${moves} moves"

# --- boot ---
# -cpu max: the host's FMA and AVX2 (TCG has them since QEMU 7.2), so that glibc's libm takes
# the same variants as on the host and the run's figures are the native ones to the digit
# (qemu64's CPU without FMA gives 2.758 um instead of 2.769, as the host does with
# GLIBC_TUNABLES=glibc.cpu.hwcaps=-FMA,-AVX2,...).
start=$(date +%s.%N)
timeout "$vm_timeout" "$qemu" -accel tcg -cpu max -m 1024 -smp 1 -nographic -no-reboot -nodefaults \
  -kernel "$vmlinuz" -initrd "$work/initrd.gz" -append 'console=ttyS0 quiet panic=-1' \
  -serial "file:$work/console.log" -serial "file:$work/candump.log.gz" -monitor none </dev/null \
  >"$work/qemu.out" 2>&1
qrc=$?
end=$(date +%s.%N)
# (the firmware's escape sequences may lead a line: cut what comes before VMRESULT)
tr -d '\r' <"$work/console.log" | sed 's/^.*VMRESULT /VMRESULT /' >"$work/console.txt"
cat "$work/console.txt"
cat "$work/qemu.out"
wall=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }')
echo "VM wall time ${wall} s (qemu exit $qrc)"
[[ $qrc -eq 124 ]] && fail "the VM did not power off within $vm_timeout s"
[[ $qrc -eq 0 ]] || fail "qemu exited $qrc"

# --- the results ---
res() { sed -n "s/^VMRESULT $1 //p" "$work/console.txt" | tail -n 1; }
kv() { tr ' ' '\n' <<<"$1" | sed -n "s/^$2=//p"; }
grep -q '^VMRESULT done' "$work/console.txt" || fail "the VM did not finish its script"
grep -q '^VMRESULT modules ok=' "$work/console.txt" || fail "the CAN modules did not load"
grep -q '^VMRESULT vcan ok mtu=72,16,16$' "$work/console.txt" || fail "vcan0-2 not created with mtu 72, 16, 16"
grep -q '^VMRESULT socketcan_test=PASS' "$work/console.txt" || fail "test_can_socketcan did not pass in the VM"
run=$(res run)
[[ -n "$run" ]] || fail "no run result"
[[ $(kv "$run" rc) == 0 ]] || fail "irb140-rt exited $(kv "$run" rc) in the VM"
[[ $(kv "$run" fault) == 0 ]] || fail "the executive reported a FAULT"
[[ $(kv "$run" completed) == 1 ]] || fail "the program did not complete"
err=$(kv "$run" max_um)
awk -v e="$err" -v m="$max_um" 'BEGIN { exit !(e + 0 == e && e <= m) }' \
  || fail "max TCP error $err um > $max_um um"
cycles=$(kv "$run" cycles)
secs=$(awk -v a="$(kv "$run" t0)" -v b="$(kv "$run" t1)" 'BEGIN { printf "%.1f", b - a }')
boot=$(res boot | tr ' ' '\n' | sed -n 's/^uptime_s=//p')
cd_res=$(res candump)
[[ -n "$cd_res" ]] || fail "no candump result"
[[ $(md5sum <"$work/candump.log.gz" | cut -d' ' -f1) == $(kv "$cd_res" md5) ]] \
  || fail "the candump log came out of the VM damaged ($(stat -c %s "$work/candump.log.gz") bytes, $(kv "$cd_res" gz_bytes) sent)"
gzip -dc "$work/candump.log.gz" >"$work/candump.log" || fail "cannot unpack the candump log"

"$source/scripts/setup-venv.sh" "$build/venv" || fail "cannot set up the venv (cantools)"
"$build/tools/dbc/irb140-dbc-gen" "$source/models/irb140-bus.yaml" >"$work/irb140-bus.dbc" \
  || fail "irb140-dbc-gen could not make the DBC of models/irb140-bus.yaml"
"$build/venv/bin/python" "$here/check_candump.py" --dbc "$work/irb140-bus.dbc" \
  --bus-file "$source/models/irb140-bus.yaml" --bus vcan0,vcan1,vcan2 --lockstep \
  --cycles "$cycles" "$work/candump.log" || fail "the candump log does not check out with the bus file and its DBC"
echo "VM: boot ${boot} s to /init, run ${secs} s for ${cycles} lockstep cycles ($(awk -v c="$cycles" -v s="$secs" 'BEGIN { printf "%.0f", c / s }') cycles/s), VM total ${wall} s"
echo "PASS: SocketCAN unit test passed in the VM, CANopen master rc 0 without FAULT, max TCP error $err um <= $max_um um, candump of vcan0-2 checks out with the bus file and its DBC"
