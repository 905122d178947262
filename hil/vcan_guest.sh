#!/usr/bin/env bash
# Runs one command on a real Linux CAN bus (vcan0) on a machine whose kernel
# has no CAN: it boots Debian's generic kernel under QEMU, with the host's /
# shared read-only (so the command runs the host's freshly built binaries and
# tools, with all their libraries), and returns the command's exit code.
#
#   hil/vcan_guest.sh [--out DIR] [--cache DIR] [--timeout S] [--env NAME=VALUE]... -- COMMAND [ARG]...
#   hil/vcan_guest.sh --prepare [--cache DIR]     fetch the kernel and build the initramfs only
#
#   --out DIR      the run's artefacts: console.log (the guest's serial console,
#                  with the command's output), dmesg.log, exit_code,
#                  guest_times, timing.json, artefacts/ (WTIM_HIL_ARTEFACT_DIR
#                  of the command).  Default: a new /tmp/wtim-hil.XXXXXX.
#   --cache DIR    kernel and initramfs cache; default $WTIM_HIL_CACHE or
#                  ~/.cache/wtim-hil.  Reused when present.
#   --timeout S    host wall-clock limit of the whole run (default 1200).
#   --env N=V      one more variable for the command.  WTIM_* and GTEST_* of
#                  the caller's environment are passed on by themselves.
#
# The command runs in the caller's working directory with WTIM_HIL_GUEST=1.
# Everything outside --out that it writes stays in the guest's RAM overlay.
#
# Environment: WTIM_HIL_SMP (1),
# WTIM_HIL_MEMORY_MB (1024), WTIM_HIL_KERNEL_PACKAGE (see guest/fetch_kernel.sh).
#
# Exit status: the command's; 124 when the run timed out; 125 when the guest
# stopped without reporting a code or QEMU failed; 126 when the guest's setup
# (modules, mounts, vcan0) failed.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)

readonly EXIT_TIMEOUT=124
readonly EXIT_NO_REPORT=125

out=""
cache=${WTIM_HIL_CACHE:-${HOME:-/root}/.cache/wtim-hil}
timeout_s=1200
prepare_only=0
extra_env=()
while (($#)); do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --cache) cache=$2; shift 2 ;;
    --timeout) timeout_s=$2; shift 2 ;;
    --env) extra_env+=("$2"); shift 2 ;;
    --prepare) prepare_only=1; shift ;;
    --) shift; break ;;
    -h | --help) sed -n '2,29p' "$0"; exit 0 ;;
    *) echo "vcan_guest: unknown option '$1' (see --help)" >&2; exit 64 ;;
  esac
done
if ((!prepare_only && $# == 0)); then
  echo "vcan_guest: no command given (usage: vcan_guest.sh [options] -- COMMAND [ARG]...)" >&2
  exit 64
fi
[[ "$timeout_s" =~ ^[0-9]+$ ]] || { echo "vcan_guest: --timeout '$timeout_s' is not a whole number of seconds" >&2; exit 64; }

command -v qemu-system-x86_64 >/dev/null || { echo "vcan_guest: qemu-system-x86_64 not found (apt-get install qemu-system-x86)" >&2; exit 1; }

kernel_root=$("$here/guest/fetch_kernel.sh" "$cache")
initrd=$("$here/guest/build_initramfs.sh" "$kernel_root" "$cache")
vmlinuz=$(ls "$kernel_root"/boot/vmlinuz-* | head -n 1)
if ((prepare_only)); then
  echo "vcan_guest: kernel $vmlinuz"
  echo "vcan_guest: initramfs $initrd"
  exit 0
fi

if [[ -z "$out" ]]; then
  out=$(mktemp -d /tmp/wtim-hil.XXXXXX)
else
  mkdir -p "$out"
  out=$(cd "$out" && pwd)
  rm -rf "$out"/{console.log,dmesg.log,exit_code,guest_times,timing.json,artefacts}
fi
mkdir -p "$out/artefacts"
case "$out" in
  *[[:space:]\'\"]*) echo "vcan_guest: --out '$out' has a space or quote, which the guest cannot mount" >&2; exit 64 ;;
esac

# The command file: the caller's directory, the variables, the command, all
# quoted for bash (the host's bash runs it inside the guest's chroot).
{
  echo "# written by hil/vcan_guest.sh; run by the guest's /init in a chroot of the host's /"
  printf 'export PATH=%q HOME=/tmp LANG=C.UTF-8 TERM=dumb WTIM_HIL_GUEST=1\n' "/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin"
  while IFS= read -r name; do
    [[ "$name" == WTIM_HIL_ARTEFACT_DIR ]] && continue
    printf 'export %s=%q\n' "$name" "${!name}"
  done < <(compgen -e | grep -E '^(WTIM_|GTEST_)' || true)
  for kv in "${extra_env[@]}"; do printf 'export %s=%q\n' "${kv%%=*}" "${kv#*=}"; done
  # Only the results share survives the guest: artefacts must go there.
  printf 'export WTIM_HIL_ARTEFACT_DIR=%q\n' "$out/artefacts"
  printf 'cd %q || exit 126\n' "$PWD"
  printf 'exec'
  printf ' %q' "$@"
  printf '\n'
} >"$out/command.sh"
printf 'WTIM_HIL_RESULTS_HOST=%s\n' "$out" >"$out/guest.conf"

# Software emulation only: where /dev/kvm exists on these machines it is
# nested and unusable (QEMU aborts on MSR 0x10a with -cpu max, and hangs in
# the BIOS with -cpu host), and TCG is what the timing criteria are set for.
accel=tcg
qemu=(qemu-system-x86_64 -accel "$accel" -machine q35 -cpu max -smp "${WTIM_HIL_SMP:-1}" -m "${WTIM_HIL_MEMORY_MB:-1024}"
  -nodefaults -nographic -serial stdio -monitor none -no-reboot
  -device isa-debug-exit,iobase=0xf4,iosize=0x04
  -virtfs "local,path=/,mount_tag=host,security_model=none,readonly=on,multidevs=remap"
  -virtfs "local,path=${out//,/,,},mount_tag=results,security_model=none"
  -kernel "$vmlinuz" -initrd "$initrd"
  -append "console=ttyS0 quiet loglevel=3 panic=-1 mitigations=off")

echo "vcan_guest: booting $(basename "$vmlinuz") under QEMU ($accel), artefacts in $out" >&2
start_ns=$(date +%s%N)
set +e
timeout --kill-after=10 "$timeout_s" "${qemu[@]}" </dev/null 2>&1 | tee "$out/console.log"
qemu_status=${PIPESTATUS[0]}
set -e
wall_s=$(awk -v a="$start_ns" -v b="$(date +%s%N)" 'BEGIN { printf "%.2f", (b - a) / 1e9 }')

guest_time() { awk -v k="$1" '$1 == k { print $2 }' "$out/guest_times" 2>/dev/null || true; }
cmd_start=$(guest_time command_start)
cmd_end=$(guest_time command_end)
if [[ -n "$cmd_start" && -n "$cmd_end" ]]; then
  command_s=$(awk -v a="$cmd_start" -v b="$cmd_end" 'BEGIN { printf "%.2f", b - a }')
  boot_s=$(awk -v w="$wall_s" -v c="$command_s" 'BEGIN { printf "%.2f", w - c }')
else
  command_s=null
  boot_s=null
fi
printf '{"accel": "%s", "kernel": "%s", "wall_s": %s, "boot_s": %s, "command_s": %s, "qemu_status": %d}\n' \
  "$accel" "$(basename "$vmlinuz")" "$wall_s" "$boot_s" "$command_s" "$qemu_status" >"$out/timing.json"
echo "vcan_guest: boot ${boot_s} s, command ${command_s} s, total ${wall_s} s (host wall clock, $accel)" >&2

if ((qemu_status == 124 || qemu_status == 137)); then
  echo "vcan_guest: timed out after ${timeout_s} s; see $out/console.log" >&2
  exit "$EXIT_TIMEOUT"
fi
# QEMU's own errors also exit 1, as a report of code 0 does: a code counts
# only together with the file the guest wrote just before reporting it.
if ((qemu_status % 2 == 0)) || [[ ! -f "$out/exit_code" ]]; then
  echo "vcan_guest: the guest stopped without reporting an exit code (QEMU status $qemu_status); see $out/console.log" >&2
  exit "$EXIT_NO_REPORT"
fi
code=$(cat "$out/exit_code")
reported=$(((qemu_status - 1) / 2))
if ((reported != (code > 127 ? 127 : code))); then
  echo "vcan_guest: QEMU reported $reported but the guest wrote $code; see $out/console.log" >&2
  exit "$EXIT_NO_REPORT"
fi
exit "$code"
