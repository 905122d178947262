#!/bin/sh
# The harness itself (ctest hil.harness_selftest): a command that fails in
# the guest fails on the host with its own exit code, and what it writes to
# WTIM_HIL_ARTEFACT_DIR reaches the host.  Without this, a harness that lost
# exit codes would turn every HIL test green.  And a run that reports "rig too
# slow" is retried once, keeping its exit code.
set -u
run=${1:?usage: harness_selftest.sh RUN_ON_VCAN OUT_DIR}
out=${2:?usage: harness_selftest.sh RUN_ON_VCAN OUT_DIR}
readonly CODE=42
rm -rf "$out"
"$run" --out "$out" -- sh -c 'test -e /sys/class/net/vcan0 || exit 1; echo from-the-bus > "$WTIM_HIL_ARTEFACT_DIR/marker"; exit '"$CODE"
status=$?
[ "$status" -eq 77 ] && exit 77
if [ "$status" -ne "$CODE" ]; then
  echo "harness_selftest: the command exited $CODE, the harness returned $status" >&2
  exit 1
fi
if [ "$(cat "$out/artefacts/marker" 2>/dev/null)" != from-the-bus ]; then
  echo "harness_selftest: the command's artefact did not reach $out/artefacts/marker" >&2
  exit 1
fi
# A run whose rig check failed is run once more, and its failure still
# stands when the second run fails too (run_on_vcan.sh).
rig=$out-rig
rm -rf "$rig"
"$run" --out "$rig" -- sh -c 'echo "rig too slow: harness selftest"; exit '"$CODE"
status=$?
if [ "$status" -ne "$CODE" ] || [ ! -e "$rig/console.rig-too-slow.log" ]; then
  echo "harness_selftest: a 'rig too slow' run was not retried once with its exit code kept (status $status)" >&2
  exit 1
fi
echo "harness_selftest: exit code $CODE and the artefact came back; a rig-too-slow run was retried once"
