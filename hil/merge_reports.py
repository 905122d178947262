#!/usr/bin/python3
"""Joins one HIL run's scenario reports into DIR/report.json and DIR/report.md.

    hil/merge_reports.py DIR        (DIR: <build>/hil, as ctest leaves it)

Reads DIR/<test>/artefacts/<scenario>/report.json (written by the scenario
tests), DIR/<test>/timing.json (the guest's boot and run times) and, when
hil/measure_slowdown.sh has run, DIR/slowdown/slowdown.json.  Exits 77
(ctest: skipped) when no scenario ran: the scenario tests are the criteria.
"""
import datetime
import json
import pathlib
import subprocess
import sys


def load(path):
    with open(path) as f:
        return json.load(f)


def commit(source):
    try:
        return subprocess.run(["git", "-C", str(source), "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 64
    root = pathlib.Path(sys.argv[1])
    scenarios = [dict(load(p), test=p.parents[2].name) for p in sorted(root.glob("*/artefacts/*/report.json"))]
    if not scenarios:
        print(f"merge_reports: no scenario report under {root}/*/artefacts/*/report.json: nothing to join")
        return 77
    guests = {p.parent.name: load(p) for p in sorted(root.glob("*/timing.json"))}
    slowdown_path = root / "slowdown" / "slowdown.json"
    merged = {
        "date_utc": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "commit": commit(pathlib.Path(__file__).resolve().parents[1]),
        "passed": all(s["passed"] for s in scenarios),
        "scenarios": scenarios,
        "guest_runs": guests,
        "slowdown": load(slowdown_path) if slowdown_path.exists() else None,
    }
    (root / "report.json").write_text(json.dumps(merged, indent=2) + "\n")

    lines = [f"# HIL report, {merged['date_utc']}, commit {merged['commit']}", "",
             f"{len(scenarios)} scenario(s), {'all passed' if merged['passed'] else 'NOT all passed'}.", ""]
    if guests:
        lines += ["| guest run | boot [s] | command [s] | accel |", "|---|---|---|---|"]
        lines += [f"| {name} | {g.get('boot_s')} | {g.get('command_s')} | {g.get('accel')} |" for name, g in guests.items()]
        lines.append("")
    if merged["slowdown"]:
        s = merged["slowdown"]["slowdown"]
        lines += [f"Guest slowdown against the host: evaluation {s['eval_ns']:.1f}x, solve {s['solve_ns']:.1f}x, "
                  f"system call {s['syscall_ns']:.1f}x (hil/measure_slowdown.sh).", ""]
    for s in scenarios:
        md = pathlib.Path(root / s["test"] / "artefacts" / s["scenario"] / "report.md")
        lines += [md.read_text() if md.exists() else f"## {s['scenario']}: report.md missing", ""]
    (root / "report.md").write_text("\n".join(lines))
    print(f"merge_reports: {root / 'report.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
