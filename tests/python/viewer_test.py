"""The run viewer of `pcdgen simulate --html` (docs/cli.md, "Run viewer") in a real headless
Chromium over the DevTools protocol:

1. the vertical coin's 10 s run (10 001 samples, more than the 2000 frames a page shows): the page
   loads without a console message, exception or dialog; its frame count is the decimation rule's,
   computed here from the CSV's rows; its frames hold the CSV's values bit for bit; screenshots at
   t = 0 and at t_final (the slider moved as a user moves it) show the robot's colour at the pixel
   where the page's documented world→pixel transform puts the logged pose, and not at the other
   pose;
2. the same CSV's page with a description, system name and controller title that are markup and
   script (`</script><script>alert(1)</script>` …): no dialog, no console message, no element the
   texts could have made, and the texts shown literally.

Exit 77 (skip) only when Chromium or python3-websocket is missing; scripts/install-deps.sh installs
both, so CI runs it."""

import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import browser  # noqa: E402

PCDGEN = os.environ["PCDGEN"]
SOURCE = os.environ["PCDGEN_SOURCE_DIR"]
MAX_FRAMES = 2000  # the rule of generator/sim/decimation.hpp, restated here
HOSTILE = ("</script><script>alert(1)</script><!-- <img src=x onerror=alert(2)> & &amp; \"q\" 'a' "
           "${alert(3)} \\u003c/script> \u2028 end")

HOSTILE_NAME = "<script>alert(4)</script>"

failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what)


def simulate(spec, out, html, stdout=None, quiet=True):
    env = dict(os.environ)
    if os.environ.get("PCDGEN_TEST_PREBUILT"):  # the coin fixture's binary, copied instead of compiled
        env["CXX"] = os.path.join(SOURCE, "tests", "cli", "copying_cxx.sh")
        env["PCDGEN_CACHE_DIR"] = os.path.join(out, "cache")
    r = subprocess.run([PCDGEN, "simulate", spec, "--controller", "pbvc", "--t-final", "10", "--no-plot",
                        "--out", out, "--html", html] + (["-q"] if quiet else []),
                       env=env, capture_output=True, text=True, timeout=300)
    if r.returncode != 0:
        print(r.stdout, r.stderr)
        raise SystemExit("pcdgen simulate failed (exit %d)" % r.returncode)
    if stdout is not None:
        stdout.append(r.stdout)
    with open(os.path.join(out, "vertical_coin-pbvc.csv")) as f:
        rows = list(csv.DictReader(f))
    return rows


def expected_frames(rows):
    stride = max(1, math.ceil(rows / MAX_FRAMES))
    frames = list(range(0, rows, stride))
    if frames[-1] != rows - 1:
        frames.append(rows - 1)
    return stride, frames


def parse_colour(text):
    return tuple(int(text[i:i + 2], 16) for i in (1, 3, 5))


def robot_pixels(page, rows, row):
    """The pose of `row` through the page's transform, as integer pixels of the arena's screenshot."""
    t = page["transform"]
    x, y = float(rows[row]["x"]), float(rows[row]["y"])
    return (round(page["inner_left"] + t["ox"] + t["scale"] * (x - t["x0"])),
            round(page["inner_top"] + t["oy"] + t["scale"] * (t["y1"] - y)))


def colour_near(pixels, at, colour, radius=2, tolerance=10):
    """Whether every pixel within `radius` of `at` is `colour` (the robot's disc has radius 8)."""
    width, height, rows = pixels
    px, py = at
    for dy in range(-radius, radius + 1):
        for dx in range(-radius, radius + 1):
            x, y = px + dx, py + dy
            if not (0 <= x < width and 0 <= y < height):
                return False
            if any(abs(a - b) > tolerance for a, b in zip(rows[y][x], colour)):
                return False
    return True


def coin_run(chrome, work):
    out = os.path.join(work, "coin")
    html = os.path.join(work, "coin.html")
    rows = simulate(os.path.join(SOURCE, "systems", "vertical_coin.yaml"), out, html)
    # `--html -`, with progress and the run's lines on: the same page, alone on standard output.
    printed = []
    simulate(os.path.join(SOURCE, "systems", "vertical_coin.yaml"), out, "-", printed, quiet=False)
    with open(html, encoding="utf-8") as f:
        check(printed[0] == f.read(), "--html - prints the page, and only the page")
    stride, frames = expected_frames(len(rows))
    check(len(frames) < len(rows), "the 10 s run is decimated (%d rows)" % len(rows))
    chrome.open("file://" + html)
    page = chrome.evaluate("""(() => {
        const v = window.pcdgenViewer, box = v.arena.getBoundingClientRect();
        return { frames: Number(document.getElementById('frame-count').textContent),
                 shown: Number(document.getElementById('frame-shown').textContent),
                 decimation: document.getElementById('decimation').textContent,
                 transform: v.transform, colours: v.colours,
                 left: box.left + window.scrollX, top: box.top + window.scrollY,
                 inner_left: v.arena.clientLeft, inner_top: v.arena.clientTop,
                 width: v.arena.width, height: v.arena.height,
                 data: JSON.parse(document.getElementById('run-data').textContent) };
    })()""")
    check(page["frames"] == len(frames), "frames: page %d, rule %d" % (page["frames"], len(frames)))
    check(str(len(rows)) in page["decimation"] and str(stride) in page["decimation"],
          "the page states the decimation: " + page["decimation"])
    data = page["data"]
    check([float(rows[i]["t"]) for i in frames] == data["t"], "frame times are the CSV's, bit for bit")
    robot = data["robots"][0]
    for key, column in (("x", "x"), ("y", "y"), ("heading", "theta")):
        check([float(rows[i][column]) for i in frames] == robot[key], "robot %s is the CSV's %s" % (key, column))
    check(len(data["robots"]) == 1, "one planar robot (x, y, theta)")
    # Every extreme of an input survives: the page's bar over each frame spans its rows' min and max.
    u = [float(r["u_roll"]) for r in rows]
    check(max(data["inputs"][0]["applied_hi"]) == max(u) and min(data["inputs"][0]["applied_lo"]) == min(u),
          "u_roll's min and max over the run are on the page")

    colour = parse_colour(page["colours"][0])
    first, last = robot_pixels(page, rows, 0), robot_pixels(page, rows, len(rows) - 1)
    check(math.dist(first, last) > 30, "the coin moves visibly (%s to %s)" % (first, last))
    for label, frame, here, there in (("t = 0", 0, first, last), ("t_final", len(frames) - 1, last, first)):
        chrome.evaluate("""(() => { const s = document.getElementById('slider'); s.value = '%d';
                            s.dispatchEvent(new Event('input')); })()""" % frame)
        check(chrome.evaluate("Number(document.getElementById('frame-shown').textContent)") == frame,
              "the slider shows frame %d" % frame)
        pixels = browser.read_png(chrome.screenshot(page["left"], page["top"], page["width"] + 2, page["height"] + 2))
        check(colour_near(pixels, here, colour), "%s: the robot's colour at its logged pose %s" % (label, here))
        check(not colour_near(pixels, there, colour, radius=0), "%s: no robot at the other pose %s" % (label, there))
    check(not chrome.complaints(), "the coin's page is silent: %s" % chrome.complaints()[:3])


def hostile_run(chrome, work):
    """The coin's CSV under a hostile system name, description and controller title, through the
    page renderer `pcdgen simulate --html` uses (tests/sim/run_viewer_page.cpp: a spec differing
    only in its description would cost a simulator compile)."""
    html = os.path.join(work, "hostile.html")
    subprocess.run([os.environ["PCDGEN_VIEWER_PAGE"], os.path.join(work, "coin", "vertical_coin-pbvc.csv"), html,
                    HOSTILE_NAME, HOSTILE, HOSTILE_NAME], check=True, timeout=60)
    with open(html, encoding="utf-8") as f:
        text = f.read()
    check(text.count("</script") == 2, "only the page's own two script blocks end in the file")
    chrome.events.clear()
    chrome.open("file://" + html)
    seen = chrome.evaluate("""({ description: document.getElementById('description').textContent,
        title: document.title, scripts: document.scripts.length, images: document.images.length })""")
    check(seen["description"] == HOSTILE, "the description shows literally: %r" % seen["description"])
    check(seen["title"] == HOSTILE_NAME + " — " + HOSTILE_NAME, "the title shows literally: %r" % seen["title"])
    check(seen["scripts"] == 2 and seen["images"] == 0, "no element came from the description: %s" % seen)
    check(not chrome.complaints(), "no dialog, console message or exception: %s" % chrome.complaints()[:3])


def main():
    chromium = browser.find_chromium()
    try:
        import websocket  # noqa: F401
    except ImportError:
        print("SKIP: python3-websocket is not installed (scripts/install-deps.sh installs it)")
        return 77
    if chromium is None:
        print("SKIP: chromium is not installed (scripts/install-deps.sh installs it; or set CHROMIUM)")
        return 77
    work = tempfile.mkdtemp(prefix="pcdgen-viewer-test-")
    chrome = None
    try:
        chrome = browser.Browser(chromium, os.path.join(work, "profile"))
        coin_run(chrome, work)
        hostile_run(chrome, work)
    finally:
        if chrome:
            chrome.close()
        shutil.rmtree(work, ignore_errors=True)
    print("%d failure(s)" % len(failures) if failures else "viewer: all checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
