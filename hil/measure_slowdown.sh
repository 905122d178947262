#!/usr/bin/env bash
# The guest's slowdown against the host (issue 5, "Timing under emulation"):
# the same CPU work (`wtim bench`: one wrench evaluation and one equilibrium
# solve, the node's inner loop) and the same system-call work (1-byte dd
# copies), timed on the host and then inside the QEMU guest, interleaved in
# REPEATS rounds so that the load from other builds hits both alike.
#
#   hil/measure_slowdown.sh BUILD_DIR [OUT_DIR] [REPEATS]
#
# Writes OUT_DIR/slowdown.json (default BUILD_DIR/hil/slowdown) with the
# medians and their ratios, and prints one line.  A measurement, not a test.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "${1:?usage: measure_slowdown.sh BUILD_DIR [OUT_DIR] [REPEATS]}" && pwd)
out=${2:-$build/hil/slowdown}
repeats=${3:-3}
wtim="$build/bin/wtim"
[[ -x "$wtim" ]] || { echo "measure_slowdown: no $wtim (cmake --build $build --target wtim)" >&2; exit 1; }
readonly ITERATIONS=20000
readonly DD_BYTES=200000  # one read and one write per byte

mkdir -p "$out"
# One round of the work, as JSON lines: the bench's object, then dd's seconds.
round_script="$out/round.sh"
cat >"$round_script" <<EOF
#!/bin/sh
"$wtim" bench --iterations $ITERATIONS | tr -d '\n '; echo
start=\$(date +%s%N)
dd if=/dev/zero of=/dev/null bs=1 count=$DD_BYTES 2>/dev/null
echo "{\"dd_ns\": \$(( \$(date +%s%N) - start ))}"
EOF
chmod +x "$round_script"

: >"$out/host.jsonl"
: >"$out/guest.jsonl"
for ((i = 0; i < repeats; ++i)); do
  sh "$round_script" >>"$out/host.jsonl"
  "$here/vcan_guest.sh" --out "$out/guest_run" -- sh -c "sh '$round_script' >'$out/guest_run/artefacts/round.jsonl'" >/dev/null
  cat "$out/guest_run/artefacts/round.jsonl" >>"$out/guest.jsonl"
done

/usr/bin/python3 - "$out" "$ITERATIONS" "$DD_BYTES" <<'EOF'
import json, statistics, sys
out, iterations, dd_bytes = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
def medians(path):
    bench, dd = [], []
    for line in open(path):
        d = json.loads(line)
        (dd if "dd_ns" in d else bench).append(d)
    return {
        "eval_ns": statistics.median(b["eval_ns"] for b in bench),
        "solve_ns": statistics.median(b["solve_ns"] for b in bench),
        "syscall_ns": statistics.median(d["dd_ns"] for d in dd) / (2 * dd_bytes),
        "rounds": len(bench),
    }
host, guest = medians(f"{out}/host.jsonl"), medians(f"{out}/guest.jsonl")
result = {
    "what": "median over rounds; wtim bench --iterations %d; dd bs=1 count=%d" % (iterations, dd_bytes),
    "host": host, "guest": guest,
    "slowdown": {k: guest[k] / host[k] for k in ("eval_ns", "solve_ns", "syscall_ns")},
}
json.dump(result, open(f"{out}/slowdown.json", "w"), indent=2)
s = result["slowdown"]
print("guest/host slowdown: evaluation %.1fx (%.2f -> %.2f us), solve %.1fx (%.1f -> %.1f us), system call %.1fx (%.2f -> %.2f us)" % (
    s["eval_ns"], host["eval_ns"] / 1e3, guest["eval_ns"] / 1e3, s["solve_ns"], host["solve_ns"] / 1e3, guest["solve_ns"] / 1e3,
    s["syscall_ns"], host["syscall_ns"] / 1e3, guest["syscall_ns"] / 1e3))
EOF
