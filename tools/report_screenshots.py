"""Screenshots of an fxtruth HTML report for the docs: the overview, one AO row and one
motion-blur row, through the same headless Chromium as the browser test.

usage: /usr/bin/python3 tools/report_screenshots.py OUTPUT/report docs/screenshots"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report_browser  # noqa: E402


def rows_of(report):
    with open(os.path.join(report, "data", "overview.js")) as f:
        text = f.read()
    return json.loads(text[text.index("push(") + 5:text.rindex(");")])["rows"]


def pick(rows, effect, setting):
    for r in rows:
        if r["effect"] == effect and r["setting"] == setting:
            return r
    return next(r for r in rows if r["effect"] == effect)


def main(report, target, ao_scene="suzanne", mb_scene="boombox"):
    os.makedirs(target, exist_ok=True)
    rows = rows_of(report)
    driver = report_browser.start(1500, 1100)
    try:
        report_browser.open_page(driver, os.path.join(report, "index.html"))
        report_browser.full_page_png(driver, os.path.join(target, "report-overview.png"), 2400)
        for effect, scene, name in (("ao", ao_scene, "report-row-ao.png"), ("motion_blur", mb_scene, "report-row-mb.png")):
            candidates = [r for r in rows if r["effect"] == effect and r["scene_id"] == scene] or \
                         [r for r in rows if r["effect"] == effect]
            # The largest radius: where a screen-space effect misses the most.
            if effect == "ao":
                top = max(r["radius"] for r in candidates)
                candidates = [r for r in candidates if r["radius"] == top]
            row = pick(candidates, effect, "dx11")
            driver.set_window_size(1500, 1100)
            report_browser.open_page(driver, os.path.join(report, row["page"]))
            # A wipe of truth against the shader, and the readout of the middle pixel.
            driver.execute_script("FXT.viewer.readout(Math.floor(FXT.viewer.width / 2), Math.floor(FXT.viewer.height / 2))")
            report_browser.full_page_png(driver, os.path.join(target, name), 1800)
    finally:
        driver.quit()


if __name__ == "__main__":
    main(*sys.argv[1:])
