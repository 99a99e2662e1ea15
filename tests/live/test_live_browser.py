#!/usr/bin/env python3
"""The live view in a real browser: headless Chromium (Debian's), driven over the
DevTools protocol (python3-websocket), opens the page during a simulated
`hrcscan run SCENARIO --live 127.0.0.1:0` at real time and reads what it displays
every 100 ms. Checks, against the run's log.csv: every displayed force is the log's
f_ez at the displayed tick (to the 2 decimals shown), every displayed safety state
the log's at that tick; the protective stop shows its reason and reflex figure; then
`hrcscan view RUN` shows the whole log and the stop. Screenshots go to ARTIFACTS.
Prints the page load time and the display lag.

  test_live_browser.py HRCSCAN SCENARIO ARTIFACTS
Without chromium: exit 77 (skipped), but a failure with CI=true.
"""
import base64
import csv
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.request

HRCSCAN, SCENARIO, ARTIFACTS = sys.argv[1], sys.argv[2], sys.argv[3]


def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


chromium = shutil.which("chromium")
if not chromium:
    if os.environ.get("CI") == "true":
        fail("chromium is not installed (scripts/setup installs it); CI=true makes that a failure")
    print("SKIP: chromium is not installed (scripts/setup installs it)")
    sys.exit(77)
try:
    import websocket  # python3-websocket
except ImportError:
    if os.environ.get("CI") == "true":
        fail("python3-websocket is not installed (scripts/setup installs it)")
    print("SKIP: python3-websocket is not installed")
    sys.exit(77)

os.makedirs(ARTIFACTS, exist_ok=True)
run_dir = os.path.join(ARTIFACTS, "run")
shutil.rmtree(run_dir, ignore_errors=True)
procs = []


def start_hrcscan(args):
    """Starts hrcscan ARGS; returns (process, url) once it prints its live-view URL."""
    p = subprocess.Popen([HRCSCAN] + args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    procs.append(p)
    deadline = time.time() + 30
    while time.time() < deadline:
        line = p.stderr.readline()
        if not line:
            fail("hrcscan %s ended before serving (exit %s)" % (" ".join(args), p.wait()))
        m = re.search(r"live view on (http://\S+)", line)
        if m:
            return p, m.group(1)
    fail("no live-view URL from hrcscan " + " ".join(args))


def shows(text, value):
    """The page's 2-decimal text is the log's value (the frame carries 9 significant digits)."""
    try:
        return abs(float(text) - float(value)) <= 0.005 + 1e-6
    except ValueError:
        return False


class DevTools:
    def __init__(self, ws_url):
        self.ws = websocket.create_connection(ws_url, timeout=30)
        self.next_id = 0
        self.events = []

    def call(self, method, **params):
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == self.next_id:
                if "error" in msg:
                    fail("%s: %s" % (method, msg["error"]))
                return msg.get("result", {})
            self.events.append(msg)

    def wait_event(self, name, timeout_s):
        deadline = time.time() + timeout_s
        while time.time() < deadline:
            for i, e in enumerate(self.events):
                if e.get("method") == name:
                    return self.events.pop(i)
            self.ws.settimeout(max(0.05, deadline - time.time()))
            try:
                self.events.append(json.loads(self.ws.recv()))
            except websocket.WebSocketTimeoutException:
                break
        fail("no %s within %s s" % (name, timeout_s))

    def eval(self, expression):
        r = self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        return r.get("result", {}).get("value")

    def screenshot(self, path):
        data = self.call("Page.captureScreenshot", format="png")["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(data))
        print("screenshot: " + path)


SNAPSHOT = """(() => {
  const s = window.hrcscanLive; const f = document.getElementById('force');
  return { frames: s ? s.frames : 0, draws: s ? s.draws : 0, records: s ? s.records : 0, t: f.dataset.t, i: f.dataset.i,
           force: f.textContent, safety: document.getElementById('safety').textContent,
           reason: document.getElementById('safety').dataset.reason || null,
           detail: document.getElementById('safety-detail').textContent,
           canvas: !!document.querySelector('#force-plot canvas'), loaded: s ? !!s.loaded : false,
           wall: Date.now() / 1000 };
})()"""

profile = tempfile.mkdtemp(prefix="hrcscan-chromium-")
browser = None
try:
    browser = subprocess.Popen([chromium, "--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run",
                                "--remote-debugging-port=0", "--remote-allow-origins=*", "--user-data-dir=" + profile,
                                "--window-size=1300,900", "about:blank"],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    port_file = os.path.join(profile, "DevToolsActivePort")
    deadline = time.time() + 30
    while not (os.path.exists(port_file) and open(port_file).read().strip()):
        if time.time() > deadline:
            fail("chromium did not open its DevTools port")
        time.sleep(0.1)
    devtools_port = int(open(port_file).read().split()[0])
    targets = json.load(urllib.request.urlopen("http://127.0.0.1:%d/json/list" % devtools_port))
    page = next(t for t in targets if t.get("type") == "page")
    dt = DevTools(page["webSocketDebuggerUrl"])
    dt.call("Page.enable")
    # The browser is up before the run starts: the page sees the run from its first seconds.
    run, url = start_hrcscan(["run", SCENARIO, "--live", "127.0.0.1:0", "--realtime-factor", "1", "--no-plot",
                              "--out", run_dir])
    t0 = time.time()
    dt.call("Page.navigate", url=url)
    dt.wait_event("Page.loadEventFired", 10)
    load_s = dt.eval("(() => { const n = performance.getEntriesByType('navigation')[0]; "
                     "return n.loadEventEnd / 1000; })()")
    print("page load (navigation start to load event, loopback): %.3f s (wall %.3f s)" % (load_s, time.time() - t0))

    snaps = []
    stop_shot = None
    while run.poll() is None:
        s = dt.eval(SNAPSHOT)
        if s and s.get("t") is not None:
            snaps.append(s)
            if s["reason"] not in (None, "ok") and stop_shot is None:
                stop_shot = time.time() + 1.5  # the plot past the stop, then the screenshot
        if stop_shot and time.time() >= stop_shot:
            dt.screenshot(os.path.join(ARTIFACTS, "live_view.png"))
            stop_shot = float("inf")
        time.sleep(0.1)
    if run.returncode != 0:
        fail("hrcscan run exited %d: %s" % (run.returncode, run.stderr.read()))
    if stop_shot is None:
        fail("the page never showed a stop")

    rows = list(csv.DictReader(open(os.path.join(run_dir, "log.csv"))))
    by_t = {round(float(r["t"]), 6): r for r in rows}
    first_stop = next((r for r in rows if r["safety"] != "ok"), None)
    if first_stop is None:
        fail("the scenario did not stop: no protective stop to check")
    if len(snaps) < 20:
        fail("only %d snapshots of the page during the run" % len(snaps))
    lags = []
    for s in snaps:
        t = round(float(s["t"]), 6)
        row = by_t.get(t)
        if row is None:
            fail("the page shows t = %s, no such tick in the log" % s["t"])
        if not shows(s["force"], row["fez"]):
            fail("at t = %s the page shows f_ez %s N, the log %s" % (s["t"], s["force"], row["fez"]))
        if s["reason"] != row["safety"]:
            fail("at t = %s the page shows safety %s, the log %s" % (s["t"], s["reason"], row["safety"]))
        if row["safety"] != "ok":
            if s["safety"] != "STOP " + row["safety"]:
                fail("the stop shows '%s', not its reason %s" % (s["safety"], row["safety"]))
            want = "reflex figure %.3f" % float(row["safety_value"])
            if want not in s["detail"]:
                fail("the stop shows '%s', not '%s'" % (s["detail"], want))
        lags.append(s["wall"] - float(s["t"]))  # paced at real time
        if not s["canvas"]:
            fail("no plot canvas on the page")
    # The display lag: wall time minus the displayed tick time, relative to its smallest
    # (the run is paced at real time). Printed, not asserted (a shared machine's figure).
    base = min(lags)
    rel = sorted(l - base for l in lags)
    print("display lag behind the newest displayed tick: median %.3f s, p90 %.3f s, max %.3f s over %d snapshots "
          "(frame period 0.05 s, snapshots every 0.1 s)" % (rel[len(rel) // 2], rel[int(0.9 * len(rel))], rel[-1],
                                                             len(rel)))
    span = snaps[-1]["wall"] - snaps[0]["wall"]
    if span > 0:
        print("page: %.1f frames/s received, %.1f redraws/s (at most 10 by design) over %.1f s"
              % ((snaps[-1]["frames"] - snaps[0]["frames"]) / span, (snaps[-1]["draws"] - snaps[0]["draws"]) / span,
                 span))
    shown_stop = [s for s in snaps if s["reason"] not in (None, "ok")]
    if len(shown_stop) == len(snaps) or not shown_stop:
        fail("the page showed %d stopped of %d snapshots: the run was not watched before and after its stop"
             % (len(shown_stop), len(snaps)))
    print("ok: %d snapshots match the log (f_ez to 0.01 N, safety); the stop %s (%.3f) shown in %d of them"
          % (len(snaps), first_stop["safety"], float(first_stop["safety_value"]), len(shown_stop)))

    # The same page for the finished run.
    view, view_url = start_hrcscan(["view", run_dir, "--live", "127.0.0.1:0", "--duration", "60"])
    dt.call("Page.navigate", url=view_url)
    dt.wait_event("Page.loadEventFired", 10)
    print("page load of hrcscan view (a second load, warm browser): %.3f s" % dt.eval(
        "performance.getEntriesByType('navigation')[0].loadEventEnd / 1000"))
    # A wait, not a timing check (the time is printed): a loaded 2-core machine took 5-10 s.
    t_view = time.time()
    deadline = t_view + 30
    while True:
        s = dt.eval(SNAPSHOT)
        if s and s["loaded"]:
            print("hrcscan view: the log loaded %.2f s after the load event" % (time.time() - t_view))
            break
        if time.time() > deadline:
            fail("hrcscan view: the page did not load the log (last snapshot: %s)" % (s,))
        time.sleep(0.1)
    if s["records"] != len(rows):
        fail("hrcscan view: the page holds %d records, the log %d rows" % (s["records"], len(rows)))
    if s["safety"] != "STOP " + first_stop["safety"] or not shows(s["force"], first_stop["fez"]):
        fail("hrcscan view shows %s / %s N, not the log's first stop %s / %s N"
             % (s["safety"], s["force"], first_stop["safety"], first_stop["fez"]))
    time.sleep(0.5)
    dt.screenshot(os.path.join(ARTIFACTS, "view.png"))
    print("ok: hrcscan view shows all %d ticks and the stop %s" % (len(rows), first_stop["safety"]))
finally:
    for p in procs:
        if p.poll() is None:
            p.terminate()
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                p.kill()
    if browser is not None:
        browser.terminate()
        try:
            browser.wait(10)
        except subprocess.TimeoutExpired:
            browser.kill()
    shutil.rmtree(profile, ignore_errors=True)
print("live browser test passed")
