#!/usr/bin/env python3
"""report.html in a browser (docs/testing.md, "The report in a browser").

  report_browser_test.py CAPFIT WORKDIR [--screenshot PNG]

A synthetic Skalak capsule (alpha 3%, a/R 0.8, two slug profiles at eps 0.02 and 0.04: no
slug-to-parachute transition, so no critical-route search, about 5 s at the fast preset) is fitted
with capfit fit, and headless Chromium loads its report.html (--dump-dom: the document as the
browser parsed it). The parsed page must hold the population overview (a section with its table,
one row per capsule, and its SVG plots) before one <details> section per capsule with a <summary>
first; every link of the overview must lead to a section id; nothing may be fetched (no script,
no src, links only within the page). With --screenshot PNG, or CAPFIT_REPORT_SCREENSHOT=PNG in
the environment, the browser also renders the page at 1200 x 2000 into PNG: the developers'
screenshot step. Exits 77 (CTest's SKIP_RETURN_CODE) when no Chromium is installed
(scripts/install-deps.sh browser installs it). Standard library only.
"""
import argparse
import html.parser
import os
import shutil
import subprocess
import sys
import time

from cli_common import fail

SKIP = 77


def browser():
    for name in (os.environ.get("CHROMIUM"), "chromium", "chromium-browser", "google-chrome"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


def run(args, what):
    p = subprocess.run(args, capture_output=True, text=True, timeout=300)
    if p.returncode != 0:
        fail("%s exited %d\n%s%s" % (what, p.returncode, p.stdout, p.stderr))
    return p.stdout


class Dom(html.parser.HTMLParser):
    """The elements of the dumped document in document order, each as (tag, attributes,
    ancestors), the ancestors as (tag, attributes) from the root (Chromium serialises every
    element closed, the void elements aside)."""

    VOID = {"meta", "br", "img", "input", "link", "hr", "col", "area", "base", "wbr", "source"}

    def __init__(self):
        super().__init__()
        self.stack, self.elements = [], []

    def handle_starttag(self, tag, attrs):
        self.elements.append((tag, dict(attrs), list(self.stack)))
        if tag not in self.VOID:
            self.stack.append((tag, dict(attrs)))

    def handle_startendtag(self, tag, attrs):  # SVG's <circle .../>
        self.elements.append((tag, dict(attrs), list(self.stack)))

    def handle_endtag(self, tag):
        while self.stack:
            if self.stack.pop()[0] == tag:
                break

    def find(self, tag, inside=None, **attrs):
        """The elements `tag` with these attributes, within an element (tag, attributes) if
        given (class_ for class)."""
        def match(a, want):
            return all(a.get(k.rstrip("_")) == v for k, v in want.items())
        return [e for e in self.elements if e[0] == tag and match(e[1], attrs) and
                (inside is None or any(t == inside[0] and match(a, inside[1]) for t, a in e[2]))]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("capfit")
    parser.add_argument("work")
    parser.add_argument("--screenshot", default=os.environ.get("CAPFIT_REPORT_SCREENSHOT"))
    args = parser.parse_args()
    chromium = browser()
    if not chromium:
        print("SKIP: no chromium, chromium-browser or google-chrome on PATH "
              "(scripts/install-deps.sh browser)")
        sys.exit(SKIP)

    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    capsule, out = os.path.join(args.work, "capsule"), os.path.join(args.work, "fit")
    start = time.monotonic()
    run([args.capfit, "synth", "--law", "sk", "--alpha", "0.03", "--size", "0.8", "--eps",
         "0.02,0.04", "--sigma", "0.003", "--preset", "fast", "--out", capsule], "capfit synth")
    run([args.capfit, "fit", capsule, "--laws", "sk", "--preset", "fast", "--quiet", "--out", out],
        "capfit fit")
    fitted = time.monotonic() - start
    report = os.path.abspath(os.path.join(out, "report.html"))
    # Its own profile, so that nothing of the user's Chromium is read or written.
    common = [chromium, "--headless", "--no-sandbox", "--disable-gpu",
              "--user-data-dir=" + os.path.join(os.path.abspath(args.work), "chromium-profile")]
    dom = Dom()
    dom.feed(run(common + ["--dump-dom", "file://" + report], "chromium --dump-dom"))

    overview = ("section", {"id": "overview"})
    if len(dom.find("section", id="overview")) != 1:
        fail("the parsed report has %d overview sections" % len(dom.find("section", id="overview")))
    rows = dom.find("tr", inside=("table", {"class": "overview"}))
    if len(dom.find("table", inside=overview, class_="overview")) != 1 or len(rows) != 2:
        fail("the overview has no table of a header and one capsule row (%d rows)" % len(rows))
    if len(dom.find("svg", inside=overview)) < 2:
        fail("the overview has %d SVG plots (alpha and the vote at least)"
             % len(dom.find("svg", inside=overview)))
    details = dom.find("details", class_="capsule")
    if len(details) != 1:
        fail("%d capsule <details> for the one capsule" % len(details))
    if [e for e in dom.elements if e[0] in ("section", "details")][0][0] != "section":
        fail("the overview does not come before the capsule sections")
    summaries = [e for e in dom.find("summary") if e[2] and e[2][-1][0] == "details"]
    if len(summaries) != len(details):
        fail("%d <summary> directly in a <details>, %d <details>" % (len(summaries), len(details)))
    ids = {e[1].get("id") for e in details}
    links = [e[1]["href"] for e in dom.find("a") if "href" in e[1]]
    if not links or any(not h.startswith("#") or h[1:] not in ids for h in links):
        fail("links %s do not all lead to a capsule section %s" % (links, sorted(ids)))
    if dom.find("script") or [e for e in dom.elements if "src" in e[1]]:
        fail("the report loads a script or a source")

    if args.screenshot:
        shot = os.path.abspath(args.screenshot)
        if os.path.exists(shot):
            os.remove(shot)
        run(common + ["--screenshot=" + shot, "--window-size=1200,2000", "file://" + report],
            "chromium --screenshot")
        with open(shot, "rb") as f:
            if f.read(8) != b"\x89PNG\r\n\x1a\n":
                fail("%s is not a PNG" % shot)
        print("screenshot: " + shot)
    print("ok: the report (%d bytes; synth and fit %.1f s) parses in %s into the overview and "
          "%d capsule section" % (os.path.getsize(report), fitted, os.path.basename(chromium),
                                  len(details)))


if __name__ == "__main__":
    main()
