#!/bin/busybox sh
# /init of the HIL guest (busybox sh, PID 1).  It brings up vcan0 with the CAN
# FD MTU, mounts the host's / read-only over 9p under a RAM overlay (so that
# the command may write anywhere, e.g. ctest's Testing/, without touching the
# host), mounts the writable results share at the host's own path of it,
# runs the command file that the host wrote there, and reports its exit code
# through isa-debug-exit.  Every way out of this script reports a code; a
# guest that powers off without one is a failure on the host side.
/bin/busybox mkdir -p /sbin /usr/bin /usr/sbin
/bin/busybox --install -s
export PATH=/bin:/sbin:/usr/bin:/usr/sbin

mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev

readonly SETUP_FAILED=126
readonly MAX_REPORTED=127  # QEMU exits with 2*code+1, which must fit a byte

stamp() { echo "$1 $(cut -d' ' -f1 /proc/uptime)" >>/results/guest_times; }

# isa-debug-exit at port 0xf4 = 244: QEMU exits at once with 2*code+1.  The
# exact code also goes to a file, since the port carries only 0..127.
report() {
  code=$1
  [ "$code" -gt "$MAX_REPORTED" ] && code=$MAX_REPORTED
  if [ -n "$results_mounted" ]; then
    echo "$1" >/results/exit_code
    dmesg >/results/dmesg.log 2>/dev/null
    sync
  fi
  printf "\\$(printf '%03o' "$code")" | dd of=/dev/port bs=1 seek=244 count=1 2>/dev/null
  echo "wtim-hil: isa-debug-exit did not stop the guest" >&2
  poweroff -f
}

fail() {
  echo "wtim-hil: guest setup failed: $*" >&2
  report "$SETUP_FAILED"
}

for m in virtio_pci 9pnet_virtio 9p overlay; do modprobe "$m" || fail "modprobe $m"; done
# msize: larger 9p messages make reading host binaries several times faster.
p9="trans=virtio,version=9p2000.L,msize=262144"
results_mounted=""
mount -t 9p -o "$p9" results /results || fail "mount the results share"
results_mounted=1
stamp kernel_up
mount -t 9p -o "$p9,ro" host /host || fail "mount the host's / over 9p"

# The host's / under a RAM overlay, so writes stay in the guest.
mkdir -p /overlay
mount -t tmpfs -o size=256m tmpfs /overlay
mkdir -p /overlay/upper /overlay/work
mount -t overlay overlay -o lowerdir=/host,upperdir=/overlay/upper,workdir=/overlay/work /newroot ||
  fail "mount the overlay of the host's /"

. /results/guest.conf || fail "read guest.conf from the results share"
[ -n "$WTIM_HIL_RESULTS_HOST" ] || fail "guest.conf has no WTIM_HIL_RESULTS_HOST"
mount -t proc proc /newroot/proc || fail "mount /proc in the new root"
mount -t sysfs sys /newroot/sys || fail "mount /sys in the new root"
mount -o bind /dev /newroot/dev || fail "bind /dev"
mkdir -p /newroot/dev/pts /newroot/dev/shm
mount -t devpts devpts /newroot/dev/pts
mount -t tmpfs tmpfs /newroot/dev/shm
# /tmp stays the overlay's: the command sees the host's files there too.
mount -t tmpfs tmpfs /newroot/run
mkdir -p "/newroot$WTIM_HIL_RESULTS_HOST"
mount -o bind /results "/newroot$WTIM_HIL_RESULTS_HOST" || fail "bind the results share at $WTIM_HIL_RESULTS_HOST"

for m in can can-raw can-bcm can-gw can-isotp can-dev vcan vxcan; do modprobe "$m" || fail "modprobe $m"; done
ip link add dev vcan0 type vcan || fail "ip link add vcan0"
ip link set vcan0 mtu 72 || fail "vcan0 mtu 72 (CAN FD)"
ip link set up vcan0 || fail "ip link set up vcan0"
# Loopback with a multicast route: LCM's udpm works between guest processes.
ip link set lo up
ip route add 224.0.0.0/4 dev lo

echo "wtim-hil: vcan0 up; running $WTIM_HIL_RESULTS_HOST/command.sh" >&2
stamp command_start
chroot /newroot /bin/bash "$WTIM_HIL_RESULTS_HOST/command.sh"
status=$?
stamp command_end
echo "wtim-hil: command exited with $status" >&2
report "$status"
