#!/usr/bin/python3
"""Drives headless Chromium through chromedriver's WebDriver HTTP API (standard library only)
against the mapper's live map page (docs/live-map.md).

  live_map_browser.py check --url URL --ready FILE --settled FILE --screenshot PNG
      tests/live_map_browser_test.sh: loads the page, writes FILE (--ready; the script then
      starts the agents), checks that a robot moves; once FILE exists (the script writes the inventory's tag count into it when the
      map has settled) checks the page's tags against the mapper's JSON and the inventory, the
      pixels at tag positions, and the EPC search; saves a screenshot.
  live_map_browser.py bench --url URL [--runs N] [--timeout-s S]
      bench/live_map_draw.sh: navigation start -> performance mark 'tags-drawn' (the first frame
      with every tag), per run, as JSON on stdout.

Exit status: 0 passed, 1 a check failed, 77 Chromium or chromedriver missing.
"""
import argparse
import base64
import json
import math
import os
import shutil
import socket
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

CHROMIUM = os.environ.get("TAGFLEET_CHROMIUM", "/usr/bin/chromium")
CHROMEDRIVER = os.environ.get("TAGFLEET_CHROMEDRIVER", "/usr/bin/chromedriver")
ELEMENT_KEY = "element-6066-11e4-a52e-4f735466cecf"  # W3C WebDriver's web element identifier.


def log(message):
    print(f"[live_map_browser] {message}", file=sys.stderr, flush=True)


class CheckFailed(Exception):
    pass


def check(condition, message):
    if not condition:
        raise CheckFailed(message)


def http_json(url, body=None, method=None, timeout=30):
    data = None if body is None else json.dumps(body).encode()
    method = method or ("GET" if body is None else "POST")
    req = urllib.request.Request(url, data=data, method=method,
                                 headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=timeout) as res:
            return json.loads(res.read() or b"null")
    except urllib.error.HTTPError as e:
        raise CheckFailed(f"{method} {url}: HTTP {e.code}: {e.read()[:400]!r}")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Browser:
    """One chromedriver process and one headless Chromium session."""

    def __init__(self, width=1280, height=900):
        self.port = free_port()
        self.profile = tempfile.mkdtemp(prefix="tagfleet-chromium-")
        self.driver = subprocess.Popen(
            [CHROMEDRIVER, f"--port={self.port}", "--allowed-ips=127.0.0.1"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        self.base = f"http://127.0.0.1:{self.port}"
        deadline = time.time() + 20
        while True:
            try:
                if http_json(self.base + "/status", timeout=2)["value"]["ready"]:
                    break
            except (OSError, CheckFailed, KeyError):
                pass
            check(time.time() < deadline, "chromedriver did not become ready in 20 s")
            time.sleep(0.1)
        args = [
            "--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
            f"--window-size={width},{height}", f"--user-data-dir={self.profile}",
            "--force-device-scale-factor=1",
            # Nothing but the page on loopback: no background fetches, and anything that still
            # tries goes to a closed local port (loopback addresses bypass the proxy).
            "--no-first-run", "--no-default-browser-check", "--disable-background-networking",
            "--disable-component-update", "--disable-sync", "--disable-extensions",
            "--disable-default-apps", "--disable-domain-reliability", "--no-pings",
            "--disable-client-side-phishing-detection", "--metrics-recording-only",
            "--proxy-server=http://127.0.0.1:9",
        ]
        caps = {"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {"binary": CHROMIUM, "args": args},
        }}}
        self.session = http_json(self.base + "/session", caps, timeout=60)["value"]["sessionId"]
        self.url = f"{self.base}/session/{self.session}"

    def close(self):
        try:
            http_json(self.url, method="DELETE", timeout=20)
        except (OSError, CheckFailed):
            pass
        self.driver.terminate()
        try:
            self.driver.wait(10)
        except subprocess.TimeoutExpired:
            self.driver.kill()
        shutil.rmtree(self.profile, ignore_errors=True)

    def navigate(self, url):
        http_json(self.url + "/url", {"url": url}, timeout=60)

    def js(self, script, *args):
        return http_json(self.url + "/execute/sync", {"script": script, "args": list(args)})["value"]

    def element(self, css):
        return http_json(self.url + "/element", {"using": "css selector", "value": css})["value"][ELEMENT_KEY]

    def type_into(self, css, text):
        http_json(f"{self.url}/element/{self.element(css)}/value", {"text": text})

    def click(self, css):
        http_json(f"{self.url}/element/{self.element(css)}/click", {})

    def screenshot(self, path):
        png = base64.b64decode(http_json(self.url + "/screenshot")["value"])
        with open(path, "wb") as f:
            f.write(png)

    def wait_for(self, script, timeout_s, what):
        deadline = time.time() + timeout_s
        while True:
            value = self.js(script)
            if value:
                return value
            check(time.time() < deadline, f"timed out after {timeout_s} s waiting for {what}")
            time.sleep(0.2)


MODEL = "const m = window.tagfleetLiveMap;"

# The tags to sample: well read, and far enough from any other tag and any robot that nothing
# else is drawn on their centre pixel.
PICK_ISOLATED = MODEL + """
const dpr = devicePixelRatio, W = m.canvas.width, H = m.canvas.height;
const px = m.tags.map((t) => m.worldToCanvas(t.x_m, t.y_m));
const robots = m.robots.map((r) => m.worldToCanvas(r.x_m, r.y_m));
const byState = new Map();
const order = m.tags.map((t, i) => i).sort((a, b) => m.tags[b].n_reads - m.tags[a].n_reads);
for (const i of order) {
  const [x, y] = px[i];
  if (x < 20 || y < 20 || x > W - 20 || y > H - 20) continue;
  let near = false;
  for (let j = 0; j < px.length && !near; j++)
    if (j !== i && Math.abs(px[j][0] - x) < 8 * dpr && Math.abs(px[j][1] - y) < 8 * dpr) near = true;
  for (const [rx, ry] of robots)
    if (Math.abs(rx - x) < 70 * dpr && Math.abs(ry - y) < 20 * dpr) near = true;
  // A missing or unplaced tag is an outline: its centre pixel is the background.
  if (near || m.tags[i].state === 'missing' || m.tags[i].state === 'unplaced') continue;
  const list = byState.get(m.tags[i].precision) || [];
  list.push(i);
  byState.set(m.tags[i].precision, list);
}
// The best-read isolated tags of every precision class in turn.
const picks = [], lists = [...byState.values()];
for (let k = 0; picks.length < arguments[0] && lists.some((l) => k < l.length); k++)
  for (const l of lists) if (k < l.length && picks.length < arguments[0]) picks.push(l[k]);
return picks.map((i) => {
  const [x, y] = px[i].map(Math.round);
  const d = m.canvas.getContext('2d').getImageData(x, y, 1, 1).data;
  const t = m.tags[i];
  return {epc: t.epc, precision: t.precision, x_m: t.x_m, y_m: t.y_m, px: [x, y],
          rgb: [d[0], d[1], d[2]], colour: m.colours[t.precision]};
});
"""


def hex_rgb(colour):
    return [int(colour[i:i + 2], 16) for i in (1, 3, 5)]


def check_live_page(args):
    browser = Browser()
    try:
        browser.navigate(args.url)
        check(browser.js(MODEL + "return !!m;"), "the page has no window.tagfleetLiveMap")
        open(args.ready, "w").close()
        n = browser.wait_for(MODEL + "return m && m.robots.length > 0 && m.robots.length;", 30,
                             "a robot on the page")
        log(f"page shows {n} robot(s) while the fleet runs")
        # A robot's pose moves between two snapshots of the page's model.
        first = browser.js(MODEL + "return m.robots.map((r) => [r.robot, r.x_m, r.y_m]);")
        start = {r: (x, y) for r, x, y in first}
        deadline, moved = time.time() + 20, None
        while moved is None:
            check(time.time() < deadline, "no robot moved on the page within 20 s")
            time.sleep(0.5)
            for r, x, y in browser.js(MODEL + "return m.robots.map((r) => [r.robot, r.x_m, r.y_m]);"):
                if r in start and math.hypot(x - start[r][0], y - start[r][1]) >= 0.1:
                    moved = (r, start[r], (x, y))
        log(f"robot {moved[0]} moved from ({moved[1][0]:.2f}, {moved[1][1]:.2f}) to "
            f"({moved[2][0]:.2f}, {moved[2][1]:.2f})")

        deadline = time.time() + args.timeout_s
        while not os.path.exists(args.settled):
            check(time.time() < deadline, f"{args.settled} did not appear")
            time.sleep(0.2)
        time.sleep(0.2)
        inventory_count = int(open(args.settled).read().split()[0])
        mapper = http_json(args.url.rstrip("/") + "/v1/live/tags")
        check(mapper["count"] == len(mapper["tags"]), "mapper JSON: count != len(tags)")
        browser.wait_for(MODEL + f"return m.tagsVersion === {mapper['version']} && m.tagsDrawnMs !== null;",
                         10, f"the page to draw tags version {mapper['version']}")
        page_count = browser.js(MODEL + "return m.tags.length;")
        log(f"tags: page {page_count}, mapper JSON {mapper['count']}, inventory {inventory_count}")
        check(page_count == mapper["count"], f"page holds {page_count} tags, mapper {mapper['count']}")
        check(page_count == inventory_count, f"page holds {page_count} tags, inventory {inventory_count}")
        page_epcs = set(browser.js(MODEL + "return m.tags.map((t) => t.epc);"))
        check(page_epcs == {t["epc"] for t in mapper["tags"]}, "page and mapper hold different EPCs")
        state = http_json(args.url.rstrip("/") + "/v1/live/state")
        page_robots = browser.js(MODEL + "return m.robots.map((r) => r.robot);")
        check(sorted(page_robots) == sorted(r["robot"] for r in state["robots"]),
              f"page robots {page_robots} vs mapper {[r['robot'] for r in state['robots']]}")
        closures = browser.js(MODEL + "return [m.loopClosures.length, m.loopClosures.filter((c) => c.cross_robot).length];")
        log(f"loop closures on the page: {closures[0]} ({closures[1]} cross-robot); mapper total "
            f"{state['loop_closures_total']}")
        check(closures[0] == len(state["loop_closures"]), "page and mapper differ in loop closures")

        # Pixels at tag positions, through the page's own world -> canvas transform.
        samples = browser.js(PICK_ISOLATED, 6)
        check(len(samples) >= 3, f"only {len(samples)} isolated tags to sample")
        for s in samples:
            log(f"pixel at {s['epc']} ({s['x_m']:.2f}, {s['y_m']:.2f}) m -> canvas {s['px']}: "
                f"rgb {s['rgb']}, {s['precision']} is {s['colour']}")
            check(s["rgb"] == hex_rgb(s["colour"]), f"{s['epc']}: pixel {s['rgb']} is not {s['colour']}")
        check(len({tuple(hex_rgb(c)) for c in browser.js(MODEL + "return Object.values(m.colours);")})
              == 3, "precision colours are not distinct")

        # Search by EPC (typed into the page's field): centred and ringed.
        target = samples[0]
        browser.type_into("#epc", target["epc"].lower())
        browser.click("#search button")
        found = browser.wait_for(MODEL + "return m.highlight;", 5, "the search to highlight a tag")
        check(found == target["epc"], f"search highlighted {found}, not {target['epc']}")
        view = browser.js(MODEL + "const c = m.worldToCanvas(arguments[0], arguments[1]);"
                          "return {c, W: m.canvas.width, H: m.canvas.height, scale: m.view.scale};",
                          target["x_m"], target["y_m"])
        check(abs(view["c"][0] - view["W"] / 2) < 1 and abs(view["c"][1] - view["H"] / 2) < 1,
              f"search did not centre on the tag: it is at {view['c']} of {view['W']}x{view['H']}")
        time.sleep(0.3)  # One frame.
        centre = browser.js(MODEL + "const d = m.canvas.getContext('2d').getImageData("
                            "Math.round(m.canvas.width / 2), Math.round(m.canvas.height / 2), 1, 1).data;"
                            "return [d[0], d[1], d[2]];")
        check(centre == hex_rgb(target["colour"]), f"centre pixel {centre} is not the tag's {target['colour']}")
        text = browser.js("return document.getElementById('found').textContent;")
        check(target["epc"] in text, f"search result text: {text!r}")
        log(f"search {target['epc'].lower()}: centred at {view['scale']:.0f} px/m, centre pixel {centre}; "
            f"{text.splitlines()[-1]}")
        missing = browser.js(MODEL + "return m.search('E2801160600002000000FFFF');")
        check(missing is False, "search for an unknown EPC claimed a tag")

        # The whole map for the screenshot.
        browser.js(MODEL + "m.search(arguments[0]); m.userMoved = false; window.dispatchEvent(new Event('resize'));",
                   target["epc"])
        time.sleep(0.5)
        browser.screenshot(args.screenshot)
        log(f"screenshot {args.screenshot}")
    finally:
        browser.close()


def bench(args):
    browser = Browser()
    times, received = [], []
    try:
        for run in range(args.runs):
            browser.navigate(args.url)
            browser.wait_for(MODEL + "return m && m.tagsDrawnMs !== null;", args.timeout_s, "tags drawn")
            t = browser.js("const m = window.tagfleetLiveMap, p = (n) => performance.getEntriesByName(n)[0];"
                           "const s = [...document.scripts].map((e) => e.src).find((u) => u.endsWith('live_map.js'));"
                           "return [p('tags-drawn').startTime, m.tags.length, m.robots.length,"
                           " p('tags-received').startTime, performance.getEntriesByName(s)[0].responseEnd, m.lastDrawMs];")
            log(f"run {run + 1}: {t[1]} tags, {t[2]} robots drawn {t[0]:.0f} ms after navigation start "
                f"(script loaded {t[4]:.0f} ms, tags fetched and parsed {t[3]:.0f} ms; a frame takes {t[5]:.0f} ms)")
            times.append(t[0])
            received.append(t[3])
        print(json.dumps({"tags": t[1], "robots": t[2], "runs_ms": [round(x, 1) for x in times],
                          "median_ms": round(statistics.median(times), 1), "max_ms": round(max(times), 1),
                          "tags_received_median_ms": round(statistics.median(received), 1),
                          "load_average": os.getloadavg()[0]}))
    finally:
        browser.close()


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    c = sub.add_parser("check")
    c.add_argument("--url", required=True)
    c.add_argument("--ready", required=True)
    c.add_argument("--settled", required=True)
    c.add_argument("--screenshot", required=True)
    c.add_argument("--timeout-s", type=float, default=120)
    b = sub.add_parser("bench")
    b.add_argument("--url", required=True)
    b.add_argument("--runs", type=int, default=5)
    b.add_argument("--timeout-s", type=float, default=30)
    args = parser.parse_args()
    for exe in (CHROMIUM, CHROMEDRIVER):
        if not os.access(exe, os.X_OK):
            log(f"{exe} is missing: skipped (install chromium and chromium-driver)")
            return 77
    try:
        check_live_page(args) if args.command == "check" else bench(args)
    except CheckFailed as e:
        log(f"FAIL: {e}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
