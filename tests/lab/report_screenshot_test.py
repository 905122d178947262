#!/usr/bin/env python3
"""Opens the HTML report of `wtim diagnose --out` in headless Chromium, takes a
screenshot, and checks that every plot rendered.

    report_screenshot_test.py WTIM_BINARY SOURCE_DIR WORK_DIR

Exits 77 (ctest SKIP_RETURN_CODE) when Debian's chromium is not installed.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402


def main(wtim, source, work):
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        print("SKIP: Debian chromium is not installed (apt-get install chromium)")
        return 77
    os.makedirs(work, exist_ok=True)
    base = os.path.join(source, "data/paper/table4_fjs1_wheel_a.toml")
    truth = os.path.join(work, "truth.toml")
    with open(base) as f, open(truth, "w") as g:
        g.write(f.read() + "\n[effects.slip_sinkage]\nn1 = 0.8\n")
    data = os.path.join(work, "data.csv")
    with open(data, "w") as f:
        subprocess.run([wtim, "sweep", "--config", truth, "--load", "50,70", "--slip=-0.3:0.6:0.15",
                        "--slip-angle", "0,15", "--as-measurements", "--drawbar-sigma", "0.4",
                        "--lateral-sigma", "0.4", "--torque-sigma", "0.02", "--sinkage-sigma", "0.0004",
                        "--seed", "5"], stdout=f, check=True)
    out = os.path.join(work, "report")
    shutil.rmtree(out, ignore_errors=True)
    subprocess.run([wtim, "diagnose", "--config", base, "--data", data, "--folds", "2", "--quiet",
                    "--candidates", "slip_sinkage,front_bulldozing", "--out", out],
                   stdout=subprocess.DEVNULL, check=True)
    page = os.path.join(out, "report.html")
    assert os.path.exists(page), "no report.html"
    with open(page) as f:
        expected = len(re.findall(r'<img class="plot"', f.read()))
    assert expected == 5, "expected 5 plots in the page, found %d" % expected
    with open(page) as f:
        html_text = f.read()
    for section in ("verdict", "parameters", "r2-by-slip-angle", "data-flags", "rejected-rows", "sigma-sources"):
        assert 'id="%s"' % section in html_text, "the page has no %s section" % section
    assert "&plusmn;" in html_text, "the parameter table gives no sigma"
    with open(os.path.join(out, "residuals.csv")) as f:
        header = f.readline().strip().split(",")
    assert "sigma_baseline_drawbar_N" in header and "sigma_after_drawbar_N" in header, header
    with open(os.path.join(out, "report.json")) as f:
        commit = json.load(f)["provenance"]["commit"]
    assert 'id="provenance"' in html_text and commit in html_text, "the page names no provenance (commit %s)" % commit
    with tempfile.TemporaryDirectory() as profile:
        flags = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking", "--no-first-run",
                 "--user-data-dir=" + profile, "--window-size=1400,2400"]
        dom = subprocess.run([chromium] + flags + ["--virtual-time-budget=5000", "--dump-dom", "file://" + page],
                             capture_output=True, text=True, timeout=120).stdout
        shot = os.path.join(work, "report_screenshot.png")
        if os.path.exists(shot):
            os.remove(shot)
        subprocess.run([chromium] + flags + ["--screenshot=" + shot, "file://" + page],
                       capture_output=True, timeout=120)
    m = re.search(r'data-plots-rendered="(\d+)/(\d+)"', dom)
    assert m, "the page's load script did not run (no data-plots-rendered in the DOM)"
    assert m.group(1) == m.group(2) == str(expected), "plots rendered: %s/%s" % (m.group(1), m.group(2))
    assert dom.count('data-rendered="yes"') == expected
    assert os.path.exists(shot), "no screenshot"
    img = mpimg.imread(shot)
    assert img.shape[0] > 1000 and img.shape[1] > 1000, "screenshot too small: %s" % (img.shape,)
    assert float(img[..., :3].std()) > 0.05, "screenshot is blank"
    print("ok: %d/%d plots rendered; screenshot %s %s" % (int(m.group(1)), expected, shot, img.shape))
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:4]))
