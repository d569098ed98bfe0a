"""Drives Debian's headless Chromium (chromium-driver, python3-selenium) over an fxtruth HTML
report opened from file://: the browser test (tests/report/report_browser_test.py) and the
README's screenshots (tools/report_screenshots.py) both use it. Missing Chromium or
chromedriver is an error, never a skip."""
import os
import time

from selenium import webdriver
from selenium.webdriver.chrome.service import Service

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"


def start(width=1400, height=1000):
    for path in (CHROMIUM, CHROMEDRIVER):
        if not os.access(path, os.X_OK):
            raise RuntimeError(f"{path} is missing: install chromium and chromium-driver (tools/bootstrap.sh --tests)")
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    # --no-sandbox: the tests run as root, where Chromium's sandbox refuses to start.
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                f"--window-size={width},{height}", "--force-device-scale-factor=1", "--hide-scrollbars"):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)


def open_page(driver, path, timeout=60.0):
    """Loads a report page and waits until its script marks it ready (or failed). Returns the
    seconds from navigation to ready."""
    begin = time.monotonic()
    driver.get("file://" + os.path.abspath(path))
    while time.monotonic() - begin < timeout:
        state = driver.execute_script(
            "return [document.body && document.body.dataset.ready, document.querySelector('p.error') && "
            "document.querySelector('p.error').textContent]")
        if state[1]:
            raise AssertionError(f"{path}: the page reports an error: {state[1]}; console: {driver.get_log('browser')}")
        if state[0] == "1":
            return time.monotonic() - begin
        time.sleep(0.05)
    raise AssertionError(f"{path}: not ready after {timeout} s; console: {driver.get_log('browser')}")


def element_png(driver, css):
    return driver.find_element("css selector", css).screenshot_as_png


def full_page_png(driver, path, height=None):
    """A screenshot of the page, the window stretched to the content's height (capped)."""
    total = driver.execute_script("return document.documentElement.scrollHeight")
    width = driver.execute_script("return window.outerWidth")
    driver.set_window_size(width, min(height or total, 4000))
    driver.save_screenshot(path)


def png_pixels(data):
    """(width, height, rows of RGB tuples) of an 8-bit RGB or RGBA PNG, the kind Chromium's
    screenshots are (no PIL or numpy in Debian's base Python)."""
    import struct
    import zlib
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, width, height, channels = 8, b"", 0, 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour not in (2, 6) or interlace:
                raise ValueError("only 8-bit RGB/RGBA non-interlaced PNGs")
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = previous[i]
            c = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * channels:x * channels + 3]) for x in range(width)])
        previous = line
    return width, height, rows


def distinct_colours(data):
    _, _, rows = png_pixels(data)
    return len({p for row in rows for p in row})
