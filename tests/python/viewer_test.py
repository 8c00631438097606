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

Skips only when Chromium or python3-websocket is missing; scripts/install-deps.sh installs
both, so CI runs it."""

import csv
import math
import os
import subprocess

import pytest

import browser  # beside this file (conftest.py puts the folder on the path)

MAX_FRAMES = 2000  # the rule of generator/sim/decimation.hpp, restated here
HOSTILE = ("</script><script>alert(1)</script><!-- <img src=x onerror=alert(2)> & &amp; \"q\" 'a' "
           "${alert(3)} \\u003c/script> \u2028 end")

HOSTILE_NAME = "<script>alert(4)</script>"


def simulate(binary, source, spec, out, html, quiet=True):
    """`pcdgen simulate --html`: the CSV's rows, and what it printed."""
    env = dict(os.environ)
    if os.environ.get("PCDGEN_TEST_PREBUILT"):  # the coin fixture's binary, copied instead of compiled
        env["CXX"] = os.path.join(source, "tests", "cli", "copying_cxx.sh")
        env["PCDGEN_CACHE_DIR"] = os.path.join(out, "cache")
    r = subprocess.run([binary, "simulate", spec, "--controller", "pbvc", "--t-final", "10", "--no-plot",
                        "--out", out, "--html", html] + (["-q"] if quiet else []),
                       env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, "pcdgen simulate failed (exit %d): %s %s" % (r.returncode, r.stdout, r.stderr)
    with open(os.path.join(out, "vertical_coin-pbvc.csv")) as f:
        return list(csv.DictReader(f)), r.stdout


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


@pytest.fixture(scope="module")
def chrome(tmp_path_factory):
    pytest.importorskip("websocket", reason="python3-websocket is not installed (scripts/install-deps.sh installs it)")
    chromium = browser.find_chromium()
    if chromium is None:
        pytest.skip("chromium is not installed (scripts/install-deps.sh installs it; or set CHROMIUM)")
    chrome = browser.Browser(chromium, str(tmp_path_factory.mktemp("profile")))
    yield chrome
    chrome.close()


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    return str(tmp_path_factory.mktemp("viewer"))


@pytest.fixture(scope="module")
def coin(work, pcdgen_binary, source_dir):
    """The vertical coin's 10 s run (10 001 samples, more than the 2000 frames a page shows): its
    CSV's rows and its page."""
    html = os.path.join(work, "coin.html")
    rows, _ = simulate(pcdgen_binary, source_dir, os.path.join(source_dir, "systems", "vertical_coin.yaml"),
                       os.path.join(work, "coin"), html)
    return rows, html


@pytest.fixture(scope="module")
def page(chrome, coin):
    """What the coin's page shows, read in the browser."""
    rows, html = coin
    chrome.open("file://" + html)
    return chrome.evaluate("""(() => {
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


# --- the coin's page ---------------------------------------------------------------------------------------


def test_html_dash_prints_the_page_alone(coin, work, pcdgen_binary, source_dir):
    """`--html -`, with progress and the run's lines on: the same page, alone on standard output."""
    _, html = coin
    _, printed = simulate(pcdgen_binary, source_dir, os.path.join(source_dir, "systems", "vertical_coin.yaml"),
                          os.path.join(work, "coin"), "-", quiet=False)
    with open(html, encoding="utf-8") as f:
        assert printed == f.read(), "--html - prints the page, and only the page"


def test_the_run_is_decimated(coin):
    rows, _ = coin
    stride, frames = expected_frames(len(rows))
    assert len(frames) < len(rows), "the 10 s run is decimated (%d rows)" % len(rows)


def test_the_frame_count_is_the_rules(coin, page):
    rows, _ = coin
    stride, frames = expected_frames(len(rows))
    assert page["frames"] == len(frames), "frames: page %d, rule %d" % (page["frames"], len(frames))
    assert str(len(rows)) in page["decimation"] and str(stride) in page["decimation"], \
        "the page states the decimation: " + page["decimation"]


def test_the_frames_are_the_csvs_bit_for_bit(coin, page):
    rows, _ = coin
    _, frames = expected_frames(len(rows))
    data = page["data"]
    assert [float(rows[i]["t"]) for i in frames] == data["t"], "frame times are the CSV's, bit for bit"
    robot = data["robots"][0]
    for key, column in (("x", "x"), ("y", "y"), ("heading", "theta")):
        assert [float(rows[i][column]) for i in frames] == robot[key], "robot %s is the CSV's %s" % (key, column)
    assert len(data["robots"]) == 1, "one planar robot (x, y, theta)"


def test_every_input_extreme_survives(coin, page):
    """The page's bar over each frame spans its rows' min and max."""
    rows, _ = coin
    u = [float(r["u_roll"]) for r in rows]
    inputs = page["data"]["inputs"][0]
    assert max(inputs["applied_hi"]) == max(u) and min(inputs["applied_lo"]) == min(u), \
        "u_roll's min and max over the run are on the page"


@pytest.mark.parametrize("label", ["t = 0", "t_final"], ids=["t0", "t_final"])
def test_the_robot_at_its_logged_pose(chrome, coin, page, label):
    """The slider moved as a user moves it; the screenshot shows the robot's colour at the pixel where
    the page's documented world→pixel transform puts the logged pose, and not at the other pose."""
    rows, _ = coin
    _, frames = expected_frames(len(rows))
    colour = parse_colour(page["colours"][0])
    first, last = robot_pixels(page, rows, 0), robot_pixels(page, rows, len(rows) - 1)
    assert math.dist(first, last) > 30, "the coin moves visibly (%s to %s)" % (first, last)
    frame, here, there = (0, first, last) if label == "t = 0" else (len(frames) - 1, last, first)
    chrome.evaluate("""(() => { const s = document.getElementById('slider'); s.value = '%d';
                        s.dispatchEvent(new Event('input')); })()""" % frame)
    assert chrome.evaluate("Number(document.getElementById('frame-shown').textContent)") == frame, \
        "the slider shows frame %d" % frame
    pixels = browser.read_png(chrome.screenshot(page["left"], page["top"], page["width"] + 2, page["height"] + 2))
    assert colour_near(pixels, here, colour), "%s: the robot's colour at its logged pose %s" % (label, here)
    assert not colour_near(pixels, there, colour, radius=0), "%s: no robot at the other pose %s" % (label, there)


def test_the_coin_page_is_silent(chrome, page):
    assert not chrome.complaints(), "the coin's page is silent: %s" % chrome.complaints()[:3]


# --- a hostile system name, description and controller title -----------------------------------------------


@pytest.fixture(scope="module")
def hostile(chrome, coin, work):
    """The coin's CSV under a hostile system name, description and controller title, through the page
    renderer `pcdgen simulate --html` uses (tests/sim/run_viewer_page.cpp: a spec differing only in its
    description would cost a simulator compile): the file's text and what the browser shows."""
    page_renderer = os.environ.get("PCDGEN_VIEWER_PAGE")
    if not page_renderer:
        pytest.fail("PCDGEN_VIEWER_PAGE names no run_viewer_page binary (ctest sets it: build/tests/run_viewer_page)")
    html = os.path.join(work, "hostile.html")
    subprocess.run([page_renderer, os.path.join(work, "coin", "vertical_coin-pbvc.csv"), html, HOSTILE_NAME, HOSTILE,
                    HOSTILE_NAME], check=True, timeout=60)
    with open(html, encoding="utf-8") as f:
        text = f.read()
    chrome.events.clear()
    chrome.open("file://" + html)
    seen = chrome.evaluate("""({ description: document.getElementById('description').textContent,
        title: document.title, scripts: document.scripts.length, images: document.images.length })""")
    return text, seen


def test_only_the_pages_own_scripts_end_in_the_file(hostile):
    text, _ = hostile
    assert text.count("</script") == 2, "only the page's own two script blocks end in the file"


def test_the_hostile_texts_show_literally(hostile):
    _, seen = hostile
    assert seen["description"] == HOSTILE, "the description shows literally: %r" % seen["description"]
    assert seen["title"] == HOSTILE_NAME + " — " + HOSTILE_NAME, "the title shows literally: %r" % seen["title"]


def test_no_element_came_from_the_hostile_texts(hostile):
    _, seen = hostile
    assert seen["scripts"] == 2 and seen["images"] == 0, "no element came from the description: %s" % seen


def test_the_hostile_page_is_silent(chrome, hostile):
    assert not chrome.complaints(), "no dialog, console message or exception: %s" % chrome.complaints()[:3]
