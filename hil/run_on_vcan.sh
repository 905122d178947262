#!/usr/bin/env bash
# How ctest runs a HIL test (label hil): on a real vcan0, whichever is at hand.
#
#   hil/run_on_vcan.sh --out DIR -- COMMAND [ARG]...
#   hil/run_on_vcan.sh --prepare [--measure-slowdown BUILD_DIR]
#                     (the fixture: fetch and build the guest once; then time the
#                     guest against the host, hil/measure_slowdown.sh, into
#                     BUILD_DIR/hil/slowdown/slowdown.json for the rig check)
#
# 1. This machine has a vcan0 (or this is the HIL guest): run COMMAND here.
# 2. Else, with qemu-system-x86_64 and busybox-static: run it inside the
#    guest of hil/vcan_guest.sh, artefacts in DIR.
# 3. Else skip (exit 77) with the reason, or fail (exit 1) when
#    WTIM_REQUIRE_VCAN=1, as CI sets it: a required bus is never skipped.
# The command sees WTIM_HIL_ARTEFACT_DIR=DIR/artefacts in every case.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)

readonly EXIT_SKIP=77
readonly ARPHRD_CAN=280

out=""
prepare=0
slowdown_build=""
while (($#)); do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --prepare) prepare=1; shift ;;
    --measure-slowdown) slowdown_build=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "run_on_vcan: unknown option '$1'" >&2; exit 64 ;;
  esac
done

native_vcan() { [[ "$(cat /sys/class/net/vcan0/type 2>/dev/null)" == "$ARPHRD_CAN" ]]; }

missing_for_qemu() {
  command -v qemu-system-x86_64 >/dev/null || { echo "qemu-system-x86_64 (apt-get install qemu-system-x86)"; return; }
  # ldd succeeds only on a dynamic executable; the initramfs needs a static one.
  if [[ ! -x /bin/busybox ]] || ldd /bin/busybox >/dev/null 2>&1; then
    echo "a static /bin/busybox (apt-get install busybox-static)"
    return
  fi
  command -v apt-get >/dev/null || { echo "apt-get, to fetch Debian's kernel"; return; }
}

if native_vcan; then
  echo "run_on_vcan: vcan0 is here; running directly"
  if ((prepare)); then
    # No emulation: no slowdown to measure, and none left from a guest run.
    [[ -z "$slowdown_build" ]] || rm -f "$slowdown_build/hil/slowdown/slowdown.json"
    exit 0
  fi
  mkdir -p "$out/artefacts"
  export WTIM_HIL_ARTEFACT_DIR="$out/artefacts"
  exec "$@"
fi

missing=$(missing_for_qemu)
if [[ -n "$missing" ]]; then
  if [[ "${WTIM_REQUIRE_VCAN:-}" == 1 ]]; then
    echo "run_on_vcan: FAIL: WTIM_REQUIRE_VCAN=1, but there is no vcan0 and no QEMU guest: missing $missing" >&2
    exit 1
  fi
  echo "run_on_vcan: SKIP: no vcan0, and the QEMU guest needs $missing (WTIM_REQUIRE_VCAN=1 makes this a failure)"
  exit "$EXIT_SKIP"
fi

if ((prepare)); then
  "$here/vcan_guest.sh" --prepare
  # One round: a figure for the rig check, not a benchmark.
  [[ -z "$slowdown_build" ]] || "$here/measure_slowdown.sh" "$slowdown_build" "$slowdown_build/hil/slowdown" 1
  exit 0
fi
[[ -n "$out" ]] || { echo "run_on_vcan: --out DIR is required" >&2; exit 64; }
# A run whose rig check failed is run once more.  "rig too slow" (the QEMU
# guest fell behind the bus, tests/hil/support/rig_headroom.cpp) says the
# scenario's criteria are no verdict on the product, and in a software-emulated
# guest it comes from the host, not the node: twice in 24 December's full runs,
# each time passing on the rerun straight after.  The second run's result
# stands; the first run's console is kept beside it.
status=0
"$here/vcan_guest.sh" --out "$out" -- "$@" || status=$?
if ((status != 0 && status != EXIT_SKIP)) && grep -q "rig too slow:" "$out/console.log" 2>/dev/null; then
  mv "$out/console.log" "$out/console.rig-too-slow.log"
  echo "run_on_vcan: the rig fell behind (see $out/console.rig-too-slow.log); running once more"
  status=0
  "$here/vcan_guest.sh" --out "$out" -- "$@" || status=$?
fi
exit "$status"
