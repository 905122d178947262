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


def slip_angle_groups(rows):
    """The rows by slip angle (rounded to 0.1 deg), in order."""
    groups = {}
    for r in rows:
        a = num(r["slip_angle_deg"])
        if a is not None:
            groups.setdefault(round(a, 1), []).append(r)
    return [(a, groups[a]) for a in sorted(groups)]


def curve(rows, channel, which):
    """(slip, prediction, its sigma or None) along slip: the mean over the rows
    at each slip (to 0.01), whose measured loads differ a little."""
    at = {}
    for r in rows:
        s, p = num(r["slip"]), num(r.get(which + "_" + channel))
        if s is None or p is None:
            continue
        at.setdefault(round(s, 2), []).append((p, num(r.get("sigma_" + which + "_" + channel))))
    out = []
    for s in sorted(at):
        ps = at[s]
        sig = [q[1] for q in ps]
        out.append((s, sum(q[0] for q in ps) / len(ps), None if None in sig else sum(sig) / len(sig)))
    return out


def panels_by_slip_angle(rows, channels, report, path):
    """Per slip angle (rows) and channel (columns): the measured points with
    their sigma as error bars, the baseline's and the recommended model's
    predictions along slip with their sigma bands (from the fit's covariance,
    when residuals.csv has them)."""
    groups = slip_angle_groups(rows)
    fig, axes = plt.subplots(len(groups), len(channels), figsize=(4.2 * len(channels), 2.8 * len(groups)),
                             squeeze=False)
    after_label = report.get("recommended") or "after (= baseline)"
    for i, (angle, g) in enumerate(groups):
        for j, c in enumerate(channels):
            ax = axes[i][j]
            meas = sorted((num(r["slip"]), num(r["measured_" + c]), num(r["sigma_" + c])) for r in g
                          if num(r["slip"]) is not None and num(r["measured_" + c]) is not None)
            if meas:
                ax.errorbar([m[0] for m in meas], [m[1] for m in meas], yerr=[m[2] or 0.0 for m in meas],
                            fmt="o", ms=3, color="k", ecolor="0.5", elinewidth=1, label="measured")
            for which, colour, label in (("baseline", "tab:red", "baseline"), ("after", "tab:blue", after_label)):
                pts = curve(g, c, which)
                if not pts:
                    continue
                xs, ys = [p[0] for p in pts], [p[1] for p in pts]
                ax.plot(xs, ys, "-", color=colour, lw=1.2, label=label)
                if all(p[2] is not None for p in pts):
                    ax.fill_between(xs, [y - p[2] for y, p in zip(ys, pts)], [y + p[2] for y, p in zip(ys, pts)],
                                    color=colour, alpha=0.2, lw=0)
            ax.set_title("slip angle %g deg: %s" % (angle, c), fontsize=9)
            ax.set_xlabel("slip")
            if i == 0 and j == 0:
                ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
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


def fmt(v):
    return "-" if v is None else "%.4g" % v


def parameters_table(report):
    """Fitted free parameters with their sigma, for the baseline and every candidate."""
    models = [report["baseline"]["fit"]] + [c for c in report["candidates"]]
    names = []
    for m in models:
        for k in (m.get("free") or {}):
            if k not in names:
                names.append(k)
    out = ['<table id="parameters"><tr><th>model</th><th>status</th>%s</tr>' % "".join(
        "<th>%s</th>" % html.escape(n) for n in names)]
    for m in models:
        if m.get("failed") or not m.get("ok", True):
            status = "failed"
        elif m.get("plausible") is False:
            status = "implausible: " + "; ".join("%s %s (%s)" % (i.get("param"), fmt(i.get("value")), i.get("range"))
                                                  for i in m.get("implausible") or [])
        else:
            status = "plausible"
        cells = []
        for n in names:
            v = (m.get("free") or {}).get(n)
            sd = (m.get("free_std") or {}).get(n)
            cells.append("<td>%s</td>" % ("-" if v is None else fmt(v) + ("" if sd is None else " &plusmn; " + fmt(sd))))
        out.append("<tr><td>%s</td><td style='text-align:left'>%s</td>%s</tr>" % (
            html.escape(m.get("effect", "")), html.escape(status), "".join(cells)))
    out.append("</table>")
    return "\n".join(out)


def r2_by_slip_angle_table(report):
    b = {round(g["slip_angle_deg"], 1): g["r2"] for g in report["baseline"].get("r2_by_slip_angle") or []}
    a = {round(g["slip_angle_deg"], 1): g["r2"] for g in report["after"].get("r2_by_slip_angle") or []}
    chans = [c for c in CHANNELS if any((g or {}).get(c) is not None for g in list(b.values()) + list(a.values()))]
    out = ['<table id="r2-by-slip-angle"><tr><th>slip angle [deg]</th>%s</tr>' % "".join(
        "<th>%s baseline</th><th>%s after</th>" % (c, c) for c in chans)]
    for angle in sorted(set(b) | set(a)):
        out.append("<tr><td>%g</td>%s</tr>" % (angle, "".join(
            "<td>%s</td><td>%s</td>" % (fmt((b.get(angle) or {}).get(c)), fmt((a.get(angle) or {}).get(c)))
            for c in chans)))
    out.append("</table>")
    return "\n".join(out)


def verdict_html(report):
    rec = report.get("recommended")
    lines = ['<div id="verdict"><p><b>Verdict.</b> %s</p>' % html.escape(report.get("verdict", ""))]
    lines.append("<p><b>Recommended effect:</b> %s</p>" % (
        html.escape(rec) if rec else "none (no candidate explains the residual)"))
    if report.get("tied"):
        lines.append("<p><b>Tied:</b> these data cannot tell %s apart.</p>" % html.escape(", ".join(report["tied"])))
    vbc = report.get("verdict_by_channel") or {}
    if vbc:
        lines.append("<ul>%s</ul>" % "".join("<li><b>%s</b>: %s</li>" % (html.escape(c), html.escape(v.get("verdict", "")))
                                              for c, v in vbc.items()))
    lines.append("</div>")
    return "\n".join(lines)


def data_html(report):
    """The data flags, every rejected row, the notes and where each sigma came from."""
    flags = report["baseline"].get("data_flags") or {}
    out = ['<h2>The data</h2>\n<table id="data-flags"><tr><th>flag</th><th>rows</th></tr>%s</table>' % "".join(
        "<tr><td style='text-align:left'>%s</td><td>%s</td></tr>" % (html.escape(k.replace("_", " ")), v)
        for k, v in flags.items())]
    rejected = report.get("rejected_rows") or []
    if isinstance(rejected, list) and rejected:
        out.append('<table id="rejected-rows"><tr><th>line</th><th>reason</th></tr>%s</table>' % "".join(
            "<tr><td>%s</td><td style='text-align:left'>%s</td></tr>" % (
                html.escape(str(r.get("line", r.get("row", "")))), html.escape(str(r.get("reason", r))))
            for r in rejected))
    else:
        out.append('<p id="rejected-rows">Rejected rows: %s.</p>' % (rejected if rejected else "none"))
    sig = report.get("scoring_sigma") or {}
    out.append('<table id="sigma-sources"><tr><th>channel</th><th>scoring sigma</th><th>from</th></tr>%s</table>' % "".join(
        "<tr><td>%s</td><td>%s</td><td style='text-align:left'>%s</td></tr>" % (
            html.escape(c), html.escape(v["sigma"] if isinstance(v.get("sigma"), str) else fmt(v.get("sigma"))),
            html.escape(str(v.get("source", "")).replace("_", " "))) for c, v in sig.items()))
    notes = report.get("notes") or []
    if notes:
        out.append("<ul id='notes'>%s</ul>" % "".join("<li>%s</li>" % html.escape(str(n)) for n in notes))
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
        ("by_slip_angle.png", "Each channel against slip, per slip angle: measured (error bars: sigma), baseline "
         "and after (bands: the prediction's sigma from the fit's covariance)",
         lambda p: panels_by_slip_angle(rows, channels, report, p)),
    ]
    parts = []
    for name, title, draw in plots:
        path = os.path.join(out_dir, name)
        draw(path)
        with open(path, "rb") as f:
            data = base64.b64encode(f.read()).decode("ascii")
        parts.append('<h2>%s</h2>\n<img class="plot" alt="%s" src="data:image/png;base64,%s">' % (
            html.escape(title), html.escape(name), data))
    page = """<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>wtim diagnose report</title>
<style>body{font-family:sans-serif;margin:2em;max-width:1400px} table{border-collapse:collapse;margin:1em 0}
td,th{border:1px solid #999;padding:3px 8px;text-align:right} img.plot{max-width:100%%;display:block}</style>
</head><body>
<h1>wtim diagnose</h1>
%s
<p>Samples: %d; baseline evaluated %d, statuses %s.</p>
<h2>Error by channel</h2>
%s
<h2>R&sup2; per slip angle</h2>
%s
<h2>Fitted parameters</h2>
%s
<h2>Candidates</h2>
%s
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
""" % (verdict_html(report), report["samples"], report["baseline"]["evaluated"],
       html.escape(json.dumps(report["baseline"]["statuses"])), rms_table(report), r2_by_slip_angle_table(report),
       parameters_table(report), candidates_table(report), data_html(report), "\n".join(parts), provenance_html(report))
    with open(os.path.join(out_dir, "report.html"), "w") as f:
        f.write(page)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: make_report.py DIR")
    main(sys.argv[1])
