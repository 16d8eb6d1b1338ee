#!/usr/bin/python3
"""flexmdo-dashboard in a real browser (headless Chromium, driven by selenium).

Starts the four discipline services, the dashboard and a study over DDS
(the example, sandwich only), and asserts on what the page shows:
  - the service list (every kind, from the status topic);
  - a progress line that advances while the study runs;
  - the load envelope at the aft fuselage root: the page's numbers equal
    the load set's (read independently with flexmdo-monitor echo) and the
    monitor's own text line (one formatting);
  - the convergence table and the section layout of results.json;
  - a second browser that connects after the study sees the same (durable
    topics and the dashboard's snapshot);
  - no JavaScript error in the browser's console, on the dashboard nor on
    the study's report.html (opened in the same browser).
The dashboard's refusals (another address than loopback without DDS
Security, a bad port, a bad recording) exit 2 naming what to fix.
Screenshots go to OUT (argument 1): dashboard-*.png, report.png.

Bounded: every process started is stopped in `finally`, with timeouts.
A missing tool (chromium, chromedriver, python3-selenium) fails the test
naming the Debian package; deploy/setup installs them.
"""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

OUT = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "dashboard-test-output")
BIN = os.environ.get("FLEXMDO_BIN_DIR", "build/bin")
SRC = os.environ.get("FLEXMDO_SOURCE_DIR", ".")


def fail(message):
    print("dashboard_test: FAILED: " + message, flush=True)
    sys.exit(1)


try:
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.by import By
except ImportError as e:
    fail("python3 cannot import selenium (%s): install the Debian package python3-selenium (deploy/setup does)" % e)
for tool, package in (("/usr/bin/chromium", "chromium"), ("/usr/bin/chromedriver", "chromium-driver")):
    if not os.access(tool, os.X_OK):
        fail("%s not found: install the Debian package %s (deploy/setup does)" % (tool, package))


class Process:
    """A child process whose output is collected by a thread."""

    def __init__(self, name, argv):
        self.name, self.lines, self.lock = name, [], threading.Lock()
        self.p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                  text=True, start_new_session=True)
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        for line in self.p.stdout:
            with self.lock:
                self.lines.append(line.rstrip("\n"))

    def output(self):
        with self.lock:
            return "\n".join(self.lines)

    def wait_for(self, pattern, timeout_s):
        end = time.time() + timeout_s
        while time.time() < end:
            m = re.search(pattern, self.output())
            if m:
                return m
            if self.p.poll() is not None:
                break
            time.sleep(0.1)
        fail("%s: no '%s' within %.0f s; its output:\n%s" % (self.name, pattern, timeout_s, self.output()))

    def stop(self):
        if self.p.poll() is None:
            os.killpg(self.p.pid, signal.SIGTERM)
            try:
                self.p.wait(10)
            except subprocess.TimeoutExpired:
                os.killpg(self.p.pid, signal.SIGKILL)
                self.p.wait(5)


def browser(profile_dir):
    o = Options()
    o.binary_location = "/usr/bin/chromium"
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1400,1900",
              "--user-data-dir=" + profile_dir, "--no-first-run", "--disable-extensions"):
        o.add_argument(a)
    o.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    d = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)
    d.set_page_load_timeout(30)
    return d


def js_errors(driver):
    return [e for e in driver.get_log("browser") if e.get("level") == "SEVERE"]


def wait(what, predicate, timeout_s, period_s=0.2):
    end = time.time() + timeout_s
    last = None
    while time.time() < end:
        try:
            last = predicate()
            if last:
                return last
        except Exception as e:  # a page mid-render
            last = e
        time.sleep(period_s)
    fail("%s not seen within %.0f s (last: %r)" % (what, timeout_s, last))


def full_screenshot(driver, path):
    height = driver.execute_script("return document.documentElement.scrollHeight")
    driver.set_window_size(1400, min(max(900, height + 40), 6000))
    time.sleep(0.3)
    driver.save_screenshot(path)


def root_cell(driver, beam, quantity, side):
    cells = driver.find_elements(
        By.CSS_SELECTOR, '#roots tr[data-beam="%s"][data-quantity="%s"] td[data-side="%s"]' % (beam, quantity, side))
    return cells[0].text if cells else None


def kilo(text):
    """'208.6 kN m' -> 208600.0"""
    return float(text.split()[0]) * 1e3


def main():
    shutil.rmtree(OUT, ignore_errors=True)
    os.makedirs(OUT)
    work = tempfile.mkdtemp(prefix="flexmdo-dashboard-test-")
    case = os.path.join(work, "case.yaml")
    text = open(os.path.join(SRC, "examples/bizjet.yaml")).read()
    text, n = re.subn(r"(\nstudy:(?:.|\n)*?concepts:)[^\n]*", r"\1 [sandwich]", text, count=1)
    if n != 1:
        fail("examples/bizjet.yaml has no study.concepts line to restrict")
    open(case, "w").write(text)
    # Refusals, each naming what to fix: another address than loopback
    # without DDS Security, a port out of range, a recording that is no samples.
    bad = os.path.join(work, "bad.jsonl")
    open(bad, "w").write('{"service_kind": "loads", "instance_id": "h/1"}\nnot json\n')
    for argv, needle in (
            (["serve", "--listen", "0.0.0.0:0"], "allowed only with a DDS Security participant profile"),
            (["serve", "--listen", "127.0.0.1:99999"], "port 99999 is outside [0, 65535]"),
            (["replay", bad, "--listen", "127.0.0.1:0"], bad + ":2: not a JSON sample")):
        r = subprocess.run([BIN + "/flexmdo-dashboard"] + argv, capture_output=True, text=True, timeout=30,
                           stdin=subprocess.DEVNULL)
        if r.returncode != 2 or needle not in r.stdout + r.stderr:
            fail("flexmdo-dashboard %s: exit %d, expected 2 and '%s'; said: %s" % (" ".join(argv), r.returncode,
                                                                                 needle, r.stdout + r.stderr))
    procs, drivers = [], []
    try:
        for name, argv in (("loads", [BIN + "/flexmdo-loads", "serve", "--threads", "2"]),
                           ("panel-sizer", [BIN + "/flexmdo-panel-sizer", "serve"]),
                           ("section-sizer", [BIN + "/flexmdo-section-sizer", "serve"]),
                           ("condensation", [BIN + "/flexmdo-condensation", "serve"])):
            procs.append(Process(name, argv))
        for p in procs:
            p.wait_for("serving as", 30)
        dash = Process("dashboard", [BIN + "/flexmdo-dashboard", "serve", "--listen", "127.0.0.1:0"])
        procs.append(dash)
        port = int(dash.wait_for(r"serving on http://127\.0\.0\.1:(\d+)/", 30).group(1))
        url = "http://127.0.0.1:%d/" % port

        d = browser(os.path.join(work, "chrome-1"))
        drivers.append(d)
        d.get(url)
        kinds = {"loads", "panel-sizer", "section-sizer", "condensation"}
        wait("the four services listed",
             lambda: kinds <= {r.get_attribute("data-kind") for r in
                               d.find_elements(By.CSS_SELECTOR, "#services tbody tr[data-live=yes]")}, 30)
        assert "live" in d.find_element(By.ID, "connection").text, d.find_element(By.ID, "connection").text
        full_screenshot(d, os.path.join(OUT, "dashboard-services.png"))

        study_dir = os.path.join(work, "study")
        study = Process("orchestrator", [BIN + "/flexmdo-orchestrator", "run", case, "--out", study_dir,
                                         "--study-id", "dashboard-test", "--quiet"])
        procs.append(study)
        lines, shot = [], False
        end = time.time() + 300
        while study.p.poll() is None and time.time() < end:
            try:
                t = d.find_element(By.CSS_SELECTOR, '[data-study="dashboard-test"] .progress-line').text
            except Exception:
                t = None
            if t and (not lines or lines[-1] != t):
                lines.append(t)
            if len(lines) >= 4 and not shot:
                full_screenshot(d, os.path.join(OUT, "dashboard-running.png"))
                shot = True
            time.sleep(0.1)
        if study.p.poll() is None:
            fail("the study did not end within 300 s:\n" + study.output())
        if study.p.returncode != 0:
            fail("the study failed (%d):\n%s" % (study.p.returncode, study.output()))
        print("progress lines seen: %d, first %r, last %r" % (len(lines), lines[:1], lines[-1:]), flush=True)
        if len(lines) < 3:
            fail("the progress line did not advance: %r" % lines)
        wait("the finished study", lambda: "finished" in d.find_element(
            By.CSS_SELECTOR, '[data-study="dashboard-test"] .progress-line').text, 30)

        # The load set, read independently of the dashboard: every durable sample of the topic.
        echo = subprocess.run([BIN + "/flexmdo-monitor", "echo", "flexmdo/loads/load_set", "--timeout-s", "5"],
                              capture_output=True, text=True, timeout=60, stdin=subprocess.DEVNULL)
        sets = [json.loads(x) for x in echo.stdout.splitlines() if x.startswith("{")]
        sets = [s for s in sets if s["study_id"] == "dashboard-test"]
        if not sets:
            fail("flexmdo-monitor echo gave no load set of the study:\n" + echo.stdout + echo.stderr)
        latest = max(sets, key=lambda s: s["outer_iteration"])
        aft = next(c for c in latest["components"] if c["role"] == "aft_fuselage")
        root = aft["static"][0]["station_m"]
        env = {(e["quantity"], e["extreme"]): e for e in aft["envelope"] if e["station_m"] == root}
        my = "bending_moment_y_N_m"
        wait("the latest iteration's load set", lambda: ("iteration %d," % latest["outer_iteration"])
             in d.find_element(By.ID, "load-header").text, 30)
        page = {side: root_cell(d, aft["beam"], my, side) for side in ("static", "max", "min", "max-gust")}
        print("page, aft root My:", page, flush=True)
        for side in ("max", "min"):
            value = env[(my, side)]["correlated"][my]
            shown = kilo(page[side])
            if abs(shown - value) > 0.051e3 + 5e-4 * abs(value):  # 4 significant digits in kN m
                fail("page shows %s My %s, the load set has %.1f N m" % (side, page[side], value))
        gust = env[(my, "max")]
        if ("H %g m" % gust["gust_gradient_m"]) not in page["max-gust"]:
            fail("page says the max My was set by '%s', the load set by H %g m" % (page["max-gust"],
                                                                                 gust["gust_gradient_m"]))
        # One formatting: the monitor's own line shows the same strings.
        mon = subprocess.run([BIN + "/flexmdo-monitor", "loads", "--study", "dashboard-test", "--timeout-s", "5"],
                             capture_output=True, text=True, timeout=60, stdin=subprocess.DEVNULL)
        block = mon.stdout.split("load set: ")
        mine = [b for b in block if ("iteration %d," % latest["outer_iteration"]) in b]
        if not mine:
            fail("flexmdo-monitor loads printed no line of iteration %d:\n%s" % (latest["outer_iteration"], mon.stdout))
        aft_line = next((l for l in mine[-1].splitlines() if l.strip().startswith(aft["beam"])), "")
        expected = "envelope [%s, %s]" % (page["min"], page["max"])
        if expected not in aft_line or ("My 1 g " + page["static"]) not in aft_line:
            fail("the monitor's line '%s' does not show the page's '%s' and 1 g %s" % (aft_line, expected,
                                                                                      page["static"]))

        # Convergence and layout against results.json.
        results = json.load(open(os.path.join(study_dir, "results.json")))
        concept = results["concepts"][0]
        rows = d.find_elements(By.CSS_SELECTOR, 'table.iterations[data-concept="sandwich"] tr')
        if len(rows) - 1 != len(concept["iterations"]):
            fail("the convergence table has %d rows, results.json %d iterations" % (len(rows) - 1,
                                                                                   len(concept["iterations"])))
        sections = len(concept["final"]["layout"])
        polygons = d.find_elements(By.CSS_SELECTOR, '#layout svg[data-concept="sandwich"] polygon')
        if len(polygons) != sections:
            fail("the layout shows %d sections, results.json %d" % (len(polygons), sections))
        full_screenshot(d, os.path.join(OUT, "dashboard-finished.png"))
        errors = js_errors(d)
        if errors:
            fail("JavaScript errors on the dashboard: %r" % errors)

        # A second browser, after the study: the same numbers at once.
        d2 = browser(os.path.join(work, "chrome-2"))
        drivers.append(d2)
        t0 = time.time()
        d2.get(url)
        wait("the late browser's load envelope", lambda: root_cell(d2, aft["beam"], my, "max") == page["max"], 20)
        print("late browser: the envelope in %.1f s" % (time.time() - t0), flush=True)
        if js_errors(d2):
            fail("JavaScript errors in the second browser: %r" % js_errors(d2))

        # The study's report in the same browser.
        d.get("file://" + os.path.join(study_dir, "report.html"))
        wait("the report's plots", lambda: len(d.find_elements(By.CSS_SELECTOR, "svg, img")) >= 3, 20)
        full_screenshot(d, os.path.join(OUT, "report.png"))
        errors = js_errors(d)
        if errors:
            fail("JavaScript errors on report.html: %r" % errors)
        print("dashboard_test: passed; screenshots in " + OUT, flush=True)
    finally:
        for d in drivers:
            try:
                d.quit()
            except Exception:
                pass
        for p in reversed(procs):
            p.stop()
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
