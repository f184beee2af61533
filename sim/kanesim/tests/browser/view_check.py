"""Opens a page of `kanesim animate` in headless Chromium (driven by chromedriver through
Selenium) as a user would, with no network, and reports what it saw as JSON on stdout:

- every console message (the caller fails on any warning or error),
- the canvas shown at two times (`#t=...&paused`): how many pixels differ, and whether
  they all lie in the region where the given points (a moving body's) appear,
- the canvas at the first time again, after a reload and after a fragment change: is
  it the same, pixel for pixel,
- the projected place of each given point at each time, and whether its pixel changed,
- the console after a malformed fragment (it must warn: the capture works).

Usage: view_check.py CONFIG.json, where CONFIG names the page, chromium, chromedriver,
the two times with the points (in N, metres) to project at each (and optionally a file to
save that screenshot to), and the margin (pixels) around them within which every changed
pixel must lie.
"""

import json
import struct
import sys
import tempfile
import zlib

from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.support.ui import WebDriverWait


def decode_png(data):
    """Width, height and rows of (r, g, b) of an 8-bit, non-interlaced RGB(A) PNG."""
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    width, height, depth, color, _, _, interlace = header
    if depth != 8 or color not in (2, 6) or interlace != 0:
        raise ValueError(f"unsupported PNG: depth {depth}, colour type {color}")
    bpp = 3 if color == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * bpp
    rows, prev, i = [], bytearray(stride), 0
    for _ in range(height):
        kind = raw[i]
        line = bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if kind == 1:
                line[x] = (line[x] + a) & 255
            elif kind == 2:
                line[x] = (line[x] + b) & 255
            elif kind == 3:
                line[x] = (line[x] + ((a + b) >> 1)) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[x] = (line[x] + pred) & 255
        rows.append([tuple(line[k:k + 3]) for k in range(0, stride, bpp)])
        prev = line
    return width, height, rows


def browser(cfg):
    options = Options()
    options.binary_location = cfg["chromium"]
    profile = tempfile.mkdtemp(prefix="kanesim-chromium-")
    for arg in [
        "--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=900,700",
        "--force-device-scale-factor=1", "--hide-scrollbars", "--no-first-run",
        "--disable-extensions", "--disable-sync", "--disable-component-update",
        "--disable-background-networking", "--disable-default-apps",
        # No network: every host resolves to nothing and every request goes to a
        # closed local port.
        "--host-resolver-rules=MAP * ~NOTFOUND", "--proxy-server=http://127.0.0.1:9",
        "--user-data-dir=" + profile,
    ]:
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(executable_path=cfg["chromedriver"]), options=options)


def show(driver, url, t, fresh, save=None):
    """Shows the page at time t (paused) and returns the canvas's pixels and place."""
    if fresh:
        driver.get("about:blank")
    driver.get(f"{url}#t={t!r}&paused")
    def drawn(d):
        shown = d.execute_script("return document.documentElement.dataset.drawn")
        return shown is not None and float(shown) == float(t)

    WebDriverWait(driver, 20).until(drawn)
    rect = driver.execute_script(
        "const r = document.getElementById('view').getBoundingClientRect();"
        "return [r.left, r.top, r.width, r.height];")
    png = driver.get_screenshot_as_png()
    if save:
        with open(save, "wb") as f:
            f.write(png)
    _, _, rows = decode_png(png)
    x0, y0, w, h = [int(round(v)) for v in rect]
    canvas = [row[x0:x0 + w] for row in rows[y0:y0 + h]]
    return canvas, (w, h)


def main():
    with open(sys.argv[1], encoding="utf-8") as f:
        cfg = json.load(f)
    url = "file://" + cfg["page"]
    driver = browser(cfg)
    report = {}
    try:
        shots, projected = [], []
        for k, shot in enumerate(cfg["shots"]):
            canvas, size = show(driver, url, shot["t"], fresh=(k == 0), save=shot.get("save"))
            shots.append(canvas)
            projected.append([driver.execute_script(
                "return window.kanesimView.project(arguments[0])", p) for p in shot["points"]])
        report["canvas"] = list(size)
        again_hash, _ = show(driver, url, cfg["shots"][0]["t"], fresh=False)
        again_load, _ = show(driver, url, cfg["shots"][0]["t"], fresh=True)
        report["same_after_fragment_change"] = again_hash == shots[0]
        report["same_after_reload"] = again_load == shots[0]
        report["console"] = driver.get_log("browser")
        a, b = shots[0], shots[1]
        w, h = size
        xs = [p[0] for ps in projected for p in ps if p]
        ys = [p[1] for ps in projected for p in ps if p]
        m = cfg["margin"]
        region = [min(xs) - m, min(ys) - m, max(xs) + m, max(ys) + m]
        changed = [(x, y) for y in range(h) for x in range(w) if a[y][x] != b[y][x]]
        report["changed"] = len(changed)
        report["region"] = region
        report["changed_outside_region"] = sum(
            1 for x, y in changed
            if not (region[0] <= x <= region[2] and region[1] <= y <= region[3]))
        report["projected"] = projected
        # Whether the pixel at each projected point differs between the two times.
        report["point_changed"] = [
            [bool(p) and 0 <= int(p[0]) < w and 0 <= int(p[1]) < h
             and a[int(p[1])][int(p[0])] != b[int(p[1])][int(p[0])] for p in ps]
            for ps in projected]
        driver.get("about:blank")
        driver.get(f"{url}#bogus=1&paused")
        WebDriverWait(driver, 20).until(
            lambda d: d.execute_script("return document.documentElement.dataset.drawn"))
        report["console_after_bad_fragment"] = driver.get_log("browser")
    finally:
        driver.quit()
    json.dump(report, sys.stdout)


if __name__ == "__main__":
    main()
