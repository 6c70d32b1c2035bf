#!/usr/bin/env bash
# Runs a guest script on a real Linux CAN stack: Debian's generic kernel under QEMU (TCG),
# booted as an uncompressed PVH vmlinux with a newc initramfs (busybox-static, the CAN
# modules, candump, the given binaries and their shared-library closure). See
# ../shared/docs/VCAN-QEMU.md. The guest gets vcan0 (classic) and vcan1 (CAN FD, MTU 72) up,
# /out shared with the host over virtio-9p (the run's out/ folder), and runs the script
# with a timeout; the verdict comes back on ttyS1 and through isa-debug-exit, and counts as
# a pass only when both agree.
#
# Usage: vm-run.sh --work DIR --script GUEST.sh [--run NAME] [--bin FILE]... [--file SRC=DEST]...
#                  [--module NAME]... [--timeout S] [--env KEY=VALUE]...
#   --work DIR     cache/ (kernel, base initramfs; reused) and run-NAME/ (this run) go here
#   --run NAME     name of this run (default: the script's name without .sh)
#   --bin FILE     an executable for /usr/local/bin (with the libraries ldd names); call it by
#                  full path: busybox sh runs its own applet of the same name (tc) otherwise
#   --file S=D     any other file, copied to D in the guest
#   --module NAME  an extra kernel module (with its dependencies)
#   --timeout S    guest script timeout in seconds (default 60); QEMU gets S + 60
#   --env K=V      passed on the kernel command line: an environment variable of /init
# Prints the kernel version and the log paths. Exit status: 0 pass, 1 fail or no verdict.
set -euo pipefail

KERNEL_PIN=linux-image-6.1.0-47-amd64-unsigned  # bookworm 12.x point release (VCAN-QEMU.md trap 4)
here=$(cd "$(dirname "$0")" && pwd)
work="" script="" run_name="" timeout_s=60
bins=() files=() modules=(can can-raw can-dev vcan 9p 9pnet_virtio virtio_pci) envs=()
while [ $# -gt 0 ]; do
  case "$1" in
    --work) work=$2; shift 2 ;;
    --script) script=$2; shift 2 ;;
    --run) run_name=$2; shift 2 ;;
    --bin) bins+=("$2"); shift 2 ;;
    --file) files+=("$2"); shift 2 ;;
    --module) modules+=("$2"); shift 2 ;;
    --timeout) timeout_s=$2; shift 2 ;;
    --env) envs+=("$2"); shift 2 ;;
    -h|--help) sed -n '2,23p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "vm-run: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[ -n "$work" ] && [ -n "$script" ] || { echo "vm-run: --work and --script are required (see --help)" >&2; exit 2; }
[ -f "$script" ] || { echo "vm-run: guest script '$script' not found" >&2; exit 2; }
for tool in qemu-system-x86_64 depmod modprobe cpio xz dpkg apt-get; do
  command -v "$tool" >/dev/null || { echo "vm-run: '$tool' is missing: run tools/install-deps.sh" >&2; exit 2; }
done
[ -x /bin/busybox ] || { echo "vm-run: /bin/busybox missing (busybox-static)" >&2; exit 2; }
mkdir -p "$work/cache" && work=$(cd "$work" && pwd)
cache=$work/cache

# --- 1. Kernel: download and unpack once, with a fallback when the pin left the archive.
kernel_dir=$cache/kernel
if [ ! -f "$kernel_dir/ready" ]; then
  rm -rf "$kernel_dir" && mkdir -p "$kernel_dir"
  package=$KERNEL_PIN
  download() { (cd "$kernel_dir" && apt-get download "$1" >/dev/null 2>&1); }
  if ! download "$package"; then
    if [ "$(id -u)" = 0 ]; then
      echo "vm-run: apt-get download $package failed; refreshing the apt lists once"
      apt-get update -qq >/dev/null 2>&1 || true
    fi
    if ! download "$package"; then
      package=$(apt-cache search --names-only '^linux-image-6\.1\.0-[0-9]+-amd64-unsigned$' | cut -d' ' -f1 | sort -V | tail -1)
      [ -n "$package" ] || { echo "vm-run: no linux-image-6.1.0-*-amd64-unsigned in the apt lists" >&2; exit 1; }
      echo "vm-run: pinned $KERNEL_PIN unavailable, falling back to $package"
      download "$package" || { echo "vm-run: apt-get download $package failed" >&2; exit 1; }
    fi
  fi
  dpkg -x "$kernel_dir"/*.deb "$kernel_dir/root"
  rm -f "$kernel_dir"/*.deb
  kver=$(ls "$kernel_dir/root/lib/modules")
  depmod -b "$kernel_dir/root" "$kver"
  # The bzImage's payload (setup header: 0x1f1 setup_sects, 0x248 offset, 0x24c length) is an
  # xz stream; the uncompressed ELF boots through its PVH entry without the 2.7 s decompression.
  bz=$kernel_dir/root/boot/vmlinuz-$kver
  u8() { od -An -tu1 -j "$2" -N1 "$1" | tr -d ' '; }
  u32() { od -An -tu4 -j "$2" -N4 "$1" | tr -d ' '; }
  setup_sects=$(u8 "$bz" $((0x1f1))); [ "$setup_sects" = 0 ] && setup_sects=4
  start=$(( (setup_sects + 1) * 512 + $(u32 "$bz" $((0x248))) ))
  dd if="$bz" bs=64K iflag=skip_bytes,count_bytes skip="$start" count="$(u32 "$bz" $((0x24c)))" status=none |
    xz -dc --single-stream > "$kernel_dir/vmlinux"
  [ "$(head -c 4 "$kernel_dir/vmlinux" | od -An -tx1 | tr -d ' ')" = 7f454c46 ] || { echo "vm-run: extracted vmlinux is not ELF" >&2; exit 1; }
  echo "$package $kver" > "$kernel_dir/ready"
fi
read -r package kver < "$kernel_dir/ready"
moddir=$kernel_dir/root/lib/modules/$kver

# Copies FILE into ROOT at the same path, plus every library ldd names for it.
add_with_libs() {
  local root=$1 file=$2 dest=${3:-$2}
  mkdir -p "$root$(dirname "$dest")" && cp -L "$file" "$root$dest"
  ldd "$file" 2>/dev/null | grep -o '/[^ ]*' | while read -r lib; do
    [ -e "$root$lib" ] || { mkdir -p "$root$(dirname "$lib")" && cp -L "$lib" "$root$lib"; }
  done
}

# --- 2. Base initramfs (busybox, modules in load order, candump/cansend), per kernel.
module_key=$(printf '%s ' "$kver" "${modules[@]}" | md5sum | cut -c1-12)
base=$cache/base-$module_key.cpio
if [ ! -f "$base" ]; then
  root=$(mktemp -d "$cache/base.XXXX")
  mkdir -p "$root"/{bin,dev,proc,sys,tmp,out,lib/modules}
  cp /bin/busybox "$root/bin/busybox"
  : > "$root/modules.order"
  for module in "${modules[@]}"; do
    modprobe -d "$kernel_dir/root" -S "$kver" --show-depends "$module" | awk '$1 == "insmod" {print $2}'
  done | awk '!seen[$0]++' | while read -r ko; do
    cp "$ko" "$root/lib/modules/" && basename "$ko" >> "$root/modules.order"
  done
  add_with_libs "$root" /usr/bin/candump /bin/candump
  add_with_libs "$root" /usr/bin/cansend /bin/cansend
  (cd "$root" && find . -mindepth 1 | LC_ALL=C sort | cpio -o -H newc --quiet) > "$base.tmp" && mv "$base.tmp" "$base"
  rm -rf "$root"
fi

# --- 3. This run's payload: /init, the guest script, binaries and files.
run=$work/run-${run_name:-$(basename "$script" .sh)}
rm -rf "$run" && mkdir -p "$run/root/bin" "$run/out"
cp "$here/init.sh" "$run/root/init" && chmod +x "$run/root/init"
cp "$script" "$run/root/guest.sh"
cp "$here/guest_lib.sh" "$run/root/guest_lib.sh"
for bin in "${bins[@]}"; do
  [ -x "$bin" ] || { echo "vm-run: --bin '$bin' is not an executable" >&2; exit 2; }
  add_with_libs "$run/root" "$bin" "/usr/local/bin/$(basename "$bin")"
done
for spec in "${files[@]}"; do
  src=${spec%%=*} dest=${spec#*=}
  [ -f "$src" ] || { echo "vm-run: --file source '$src' not found" >&2; exit 2; }
  mkdir -p "$run/root$(dirname "$dest")" && cp -L "$src" "$run/root$dest"
done
(cd "$run/root" && find . -mindepth 1 | LC_ALL=C sort | cpio -o -H newc --quiet) > "$run/payload.cpio"
cat "$base" "$run/payload.cpio" > "$run/initrd.cpio"   # the kernel unpacks both archives

# --- 4. Boot.
append="console=ttyS0 quiet loglevel=3 panic=-1 rdinit=/init SALOAM_GUEST_TIMEOUT=$timeout_s"
for e in "${envs[@]}"; do append+=" $e"; done
start_s=$(date +%s.%N)
set +e
timeout -k 5 $((timeout_s + 60)) qemu-system-x86_64 -machine pc -accel tcg -cpu max -smp 1 -m 256M \
  -nographic -nodefaults -no-user-config -no-reboot -kernel "$kernel_dir/vmlinux" -initrd "$run/initrd.cpio" \
  -append "$append" -serial "file:$run/console.log" -serial "file:$run/results.txt" \
  -virtfs "local,path=$run/out,mount_tag=host0,security_model=none" \
  -device isa-debug-exit,iobase=0xf4,iosize=0x04 < /dev/null
qemu_rc=$?
set -e
elapsed=$(awk -v a="$start_s" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')

echo "vm-run: kernel $package ($kver), boot+test+power-off ${elapsed} s"
echo "vm-run: console log   $run/console.log"
echo "vm-run: results log   $run/results.txt"
echo "vm-run: guest output  $run/out/"
sed 's/^/guest| /' "$run/results.txt"
verdict=$(grep -a '^SALOAM-VM-VERDICT ' "$run/results.txt" | tail -1 | cut -d' ' -f2 || true)
case "$qemu_rc" in
  1) exit_verdict=PASS ;;
  3) exit_verdict=FAIL ;;
  124|137) echo "vm-run: host timeout ($((timeout_s + 60)) s) fired"; exit_verdict=NONE ;;
  *) exit_verdict=NONE ;;
esac
if [ "$verdict" = PASS ] && [ "$exit_verdict" = PASS ]; then
  echo "vm-run: PASS (ttyS1 and isa-debug-exit agree)"
  exit 0
fi
echo "vm-run: FAIL (ttyS1 verdict '${verdict:-none}', QEMU exit $qemu_rc = ${exit_verdict})"
tail -20 "$run/console.log" | sed 's/^/console| /'
exit 1
