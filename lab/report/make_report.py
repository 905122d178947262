#!/usr/bin/env python3
"""HTML report of `wtim diagnose --out DIR`.

Reads DIR/report.json and DIR/residuals.csv (written by wtim diagnose) and
writes DIR/report.html with PNG plots (matplotlib, Agg backend) beside it.
The HTML embeds the plots as data URIs, so it is self-contained.

    /usr/bin/python3 make_report.py DIR
"""
import base64
import csv
import html
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

CHANNELS = ["drawbar_N", "lateral_N", "torque_Nm", "sinkage_m"]


def load_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(text):
    try:
        v = float(text)
        return v if math.isfinite(v) else None
    except (TypeError, ValueError):
        return None


def present_channels(rows):
    return [c for c in CHANNELS if any(num(r["measured_" + c]) is not None for r in rows)]


def pairs(rows, channel, which, x_key=None):
    xs, ys = [], []
    for r in rows:
        m, p = num(r["measured_" + channel]), num(r[which + "_" + channel])
        if m is None or p is None:
            continue
        if x_key is None:
            xs.append(m)
            ys.append(p)
        else:
            xs.append(float(r[x_key]))
            ys.append(m - p)
    return xs, ys


def measured_vs_predicted(rows, channels, path):
    fig, axes = plt.subplots(1, len(channels), figsize=(4.2 * len(channels), 4.0), squeeze=False)
    for ax, c in zip(axes[0], channels):
        for which, colour in (("baseline", "tab:red"), ("after", "tab:blue")):
            xs, ys = pairs(rows, c, which)
            ax.scatter(xs, ys, s=12, alpha=0.7, color=colour, label=which)
        xs, _ = pairs(rows, c, "baseline")
        if xs:
            lo, hi = min(xs), max(xs)
            ax.plot([lo, hi], [lo, hi], "k--", lw=1, label="y = x")
        ax.set_xlabel("measured " + c)
        ax.set_ylabel("predicted " + c)
        ax.legend(fontsize=8)
    fig.suptitle("Measured against predicted")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def residual_vs(rows, channels, x_key, x_label, path):
    fig, axes = plt.subplots(2, len(channels), figsize=(4.2 * len(channels), 6.5), squeeze=False)
    for col, c in enumerate(channels):
        sig = [num(r["sigma_" + c]) for r in rows if num(r["sigma_" + c]) is not None]
        s = sorted(sig)[len(sig) // 2] if sig else None
        for row, which in enumerate(("baseline", "after")):
            ax = axes[row][col]
            xs, ys = pairs(rows, c, which, x_key)
            ax.scatter(xs, ys, s=12, alpha=0.7, color="tab:red" if which == "baseline" else "tab:blue")
            ax.axhline(0.0, color="k", lw=1)
            if s:
                ax.axhspan(-s, s, color="0.85", zorder=0, label="+-1 sigma")
            ax.set_xlabel(x_label)
            ax.set_ylabel(which + ": measured - predicted " + c)
    fig.suptitle("Residual against " + x_label + " (top: baseline, bottom: after)")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def ranking(report, path):
    cands = [c for c in report["candidates"] if c.get("ok")]
    names = [c["effect"] for c in cands]
    scores = [c["cv_score"] for c in cands]
    fig, ax = plt.subplots(figsize=(7.0, 0.5 * max(3, len(names)) + 1.5))
    colours = ["tab:green" if n == report.get("recommended") else "tab:gray" for n in names]
    ax.barh(names[::-1], scores[::-1], color=colours[::-1])
    base = report["baseline"]["fit"]["cv_score"]
    ax.axvline(base, color="tab:red", lw=2, label="baseline %.3g" % base)
    ax.axvline(1.0, color="k", ls="--", lw=1, label="noise level")
    ax.set_xlabel("held-out RMS of residual / sigma (k-fold CV)")
    ax.set_title("Candidate effects, ranked")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def rms_table(report):
    out = ["<table><tr><th>channel</th><th>sigma</th><th>baseline RMS</th><th>after RMS</th>"
           "<th>baseline R&sup2;</th><th>after R&sup2;</th></tr>"]
    b, a = report["baseline"], report["after"]
    for c in CHANNELS:
        if b["rms"].get(c) is None:
            continue
        cells = [b["sigma"][c], b["rms"][c], a["rms"][c], b["r2"][c], a["r2"][c]]
        out.append("<tr><td>%s</td>%s</tr>" % (c, "".join(
            "<td>%s</td>" % ("-" if v is None else "%.4g" % v) for v in cells)))
    out.append("</table>")
    return "\n".join(out)


def candidates_table(report):
    out = ["<table><tr><th>effect</th><th>held-out RMS/sigma</th><th>&Delta;BIC</th><th>acts on</th>"
           "<th>description</th><th>source</th></tr>"]
    for c in report["candidates"]:
        out.append("<tr><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td></tr>" % (
            html.escape(c["effect"]), "%.4g" % c["cv_score"] if c.get("ok") else html.escape(c.get("error", "")),
            "%.4g" % c["delta_bic"] if c.get("ok") else "-", html.escape(c.get("acts_on", "")),
            html.escape(c.get("description", "")), html.escape(c.get("source", ""))))
    out.append("</table>")
    return "\n".join(out)


def provenance_html(report):
    """What the report came from: version, commit, files with SHA-256, seed."""
    p = report.get("provenance")
    if not p:
        return "<p>Provenance: not recorded in report.json.</p>"
    files = [p.get("config") or {}] + list(p.get("data") or [])
    rows = "".join("<tr><td style='text-align:left'>%s</td><td style='text-align:left'><code>%s</code></td></tr>" % (
        html.escape(str(f.get("path"))), html.escape(str(f.get("sha256")))) for f in files if f)
    return ('<h2>Provenance</h2>\n<p id="provenance">wtim %s, commit %s, seed %s</p>\n'
            "<table><tr><th>file</th><th>SHA-256</th></tr>%s</table>") % (
        html.escape(str(p.get("version"))), html.escape(str(p.get("commit"))), html.escape(str(p.get("seed"))), rows)


def main(out_dir):
    with open(os.path.join(out_dir, "report.json")) as f:
        report = json.load(f)
    rows = load_rows(os.path.join(out_dir, "residuals.csv"))
    channels = present_channels(rows)
    plots = [
        ("measured_vs_predicted.png", "Measured against predicted, per channel",
         lambda p: measured_vs_predicted(rows, channels, p)),
        ("residual_vs_slip.png", "Residual against slip, before and after",
         lambda p: residual_vs(rows, channels, "slip", "slip", p)),
        ("residual_vs_slip_angle.png", "Residual against slip angle, before and after",
         lambda p: residual_vs(rows, channels, "slip_angle_deg", "slip angle [deg]", p)),
        ("ranking.png", "Effect ranking", lambda p: ranking(report, p)),
    ]
    parts = []
    for name, title, draw in plots:
        path = os.path.join(out_dir, name)
        draw(path)
        with open(path, "rb") as f:
            data = base64.b64encode(f.read()).decode("ascii")
        parts.append('<h2>%s</h2>\n<img class="plot" alt="%s" src="data:image/png;base64,%s">' % (
            html.escape(title), html.escape(name), data))
    rec = report.get("recommended")
    page = """<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>wtim diagnose report</title>
<style>body{font-family:sans-serif;margin:2em;max-width:1400px} table{border-collapse:collapse;margin:1em 0}
td,th{border:1px solid #999;padding:3px 8px;text-align:right} img.plot{max-width:100%%;display:block}</style>
</head><body>
<h1>wtim diagnose</h1>
<p><b>Recommended effect:</b> %s</p>
<p><b>Evidence:</b> %s</p>
<p>Samples: %d; baseline evaluated %d, statuses %s.</p>
<h2>Error by channel</h2>
%s
<h2>Candidates</h2>
%s
%s
%s
<script>
// Marks each plot that the browser decoded, for the headless-Chromium test.
window.addEventListener("load", function () {
  var imgs = document.querySelectorAll("img.plot"), ok = 0;
  imgs.forEach(function (i) { if (i.complete && i.naturalWidth > 0) { i.setAttribute("data-rendered", "yes"); ok++; } });
  document.body.setAttribute("data-plots-rendered", ok + "/" + imgs.length);
});
</script>
</body></html>
""" % (html.escape(rec) if rec else "none (no candidate explains the residual)",
       html.escape(report.get("verdict", "")), report["samples"], report["baseline"]["evaluated"],
       html.escape(json.dumps(report["baseline"]["statuses"])), rms_table(report), candidates_table(report),
       "\n".join(parts), provenance_html(report))
    with open(os.path.join(out_dir, "report.html"), "w") as f:
        f.write(page)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: make_report.py DIR")
    main(sys.argv[1])
