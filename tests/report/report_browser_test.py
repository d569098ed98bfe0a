"""The HTML report in a real browser: a small sweep (one manifest scene whose name is markup,
AO and motion blur, a spec name with quotes) goes through `fxtruth report`, then Debian's
headless Chromium opens the pages from file:// and checks: no console errors, every picture
and plot drawn, a screenshot that is not blank, the wipe slider and the A/B flip change the
pixels shown, the readout shows the truth's and the shader's values at a known pixel (read
from the EXRs with oiiotool), and the scene name and a setting with quotes show as text
while nothing they hold runs. Chromium or chromedriver missing is a failure.

usage: report_browser_test.py FXTRUTH_BINARY SOURCE_DIR"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

SOURCE = sys.argv[2]
sys.path.insert(0, os.path.join(SOURCE, "tools"))
import report_browser  # noqa: E402
from selenium.common.exceptions import NoAlertPresentException  # noqa: E402
from selenium.webdriver.common.action_chains import ActionChains  # noqa: E402

FXTRUTH = sys.argv[1]
XSS_NAME = "<img src=x onerror=alert(1)>"
QUOTED_SETTING = "dx11 \"quoted\" it's </script><img src=y onerror=alert(2)>"
SPEC_NAME = "spec \"with\" 'quotes'"
failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what, flush=True)
    if not condition:
        failures.append(what)


def run(*args):
    result = subprocess.run([FXTRUTH, "-q", *args], capture_output=True, text=True)
    if result.returncode != 0:
        raise SystemExit(f"fxtruth {' '.join(args)} failed ({result.returncode}): {result.stderr}")


def exr_pixels(path):
    """{(x, y): {channel: value}} of an EXR, from iinfo and oiiotool."""
    info = subprocess.run(["iinfo", "-v", path], capture_output=True, text=True, check=True).stdout
    channels = re.search(r"channel list: (.*)", info).group(1).split(", ")
    dump = subprocess.run(["oiiotool", "--dumpdata", path], capture_output=True, text=True, check=True).stdout
    return {(int(m.group(1)), int(m.group(2))): dict(zip(channels, (float(v) for v in m.group(3).split())))
            for m in re.finditer(r"Pixel \((\d+), (\d+)\): (.*)", dump)}


def exr_values(path, x, y):
    return exr_pixels(path)[(x, y)]


def close(shown, expected, what):
    numbers = [float(v) for v in re.findall(r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?", shown)]
    ok = len(numbers) >= len(expected) and all(
        abs(a - b) <= 2e-3 * max(1.0, abs(b)) for a, b in zip(numbers, expected))
    check(ok, f"{what}: readout '{shown}' shows {expected}")


def console_errors(driver, page):
    errors = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
    check(not errors, f"{page}: no console errors {errors if errors else ''}")


def no_alert(driver, page):
    try:
        text = driver.switch_to.alert.text
        check(False, f"{page}: no dialog opened (one did: {text})")
    except NoAlertPresentException:
        check(True, f"{page}: no dialog opened")


def main():
    work = tempfile.mkdtemp(prefix="fxtruth-report-browser-")
    scene = os.path.join(work, "xss.scene.json")
    with open(scene, "w") as f:
        json.dump({"name": XSS_NAME, "resolution": [64, 36],
                   "effects": {"ao": {"radii": [0.5]}, "motion_blur": {}},
                   "camera": {"position": [0, 1.2, 3.5], "look_at": [0, 0.4, 0], "fov_y_deg": 50, "near": 0.05, "far": 100},
                   "background": [0.6, 0.7, 0.9], "lighting": {"ambient": 1.0},
                   "objects": [{"name": "floor", "shape": "plane", "size": [8, 8], "material": {"base_color": [0.7, 0.7, 0.7]}},
                               {"name": "block", "shape": "box", "size": [0.8, 0.8, 0.8], "transform": {"translation": [0, 0.4, 0]},
                                "material": {"base_color": [0.8, 0.3, 0.2]},
                                "motion": {"linear_velocity": [0.3, 0, 0]}}]}, f)
    spec = os.path.join(work, "small.sweep.json")
    with open(spec, "w") as f:
        json.dump({"name": SPEC_NAME, "scenes": [scene],
                   "truth": {"ao": {"target_stderr": 0.02, "min_samples": 32, "max_samples": 256, "replicates": 8},
                             "motion_blur": {"target_stderr": 0.02, "min_samples": 32, "max_samples": 256, "replicates": 8}},
                   "ao": [{"tier": "dx11", "taps": [4, 8]}], "motion_blur": [{"tier": ["dx11", "current-gen"]}],
                   "timing_repeats": 1}, f)
    out = os.path.join(work, "out")
    run("sweep", spec, "-o", out, "--no-report")
    # A setting label with quotes and markup: the spec grammar makes labels from knob values,
    # so it is written into the results as a hostile table would hold it. The row's images are
    # then found in the store by its key, the way a report of a rerun finds reused rows.
    with open(os.path.join(out, "results.json")) as f:
        results = json.load(f)
    rows = results["rows"]
    quoted = next(i for i, r in enumerate(rows) if r["effect"] == "motion_blur" and r["setting"] == "current-gen")
    rows[quoted]["setting"] = QUOTED_SETTING
    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump(results, f)
    # Beside each row's EXRs: PNG previews, and an error-EXR header that names the row.
    images = os.path.join(out, "images")
    check(not os.path.exists(os.path.join(out, "report")), "sweep --no-report wrote no report")
    for k, r in enumerate(rows):
        if k == quoted:
            continue  # its setting was rewritten above
        stem = f"{r['scene_id']}.{r['effect']}" + (f".r{r['radius']:g}" if r["effect"] == "ao" else "") + \
               f".{re.sub(r'[^A-Za-z0-9._-]', '_', r['setting'])}.{r['row_key'][:8]}"
        check(all(os.path.exists(os.path.join(images, stem + s)) for s in (".png", ".error.png")), f"{stem}: PNG previews")
        header = subprocess.run(["iinfo", "-v", os.path.join(images, stem + ".error.exr")], capture_output=True,
                                text=True, check=True).stdout
        check(all(f'fxtruth.{k}: "{v}"' in header for k, v in (
            ("scene", XSS_NAME), ("setting", r["setting"]), ("truth_key", r["gt.key"]), ("row_key", r["row_key"]),
            ("version.fxtruth", r["version.fxtruth"]), ("version.shaders", r["version.shaders"]))),
            f"{stem}: the error EXR's header names scene, setting, truth, row and versions")
    run("report", out)
    report = os.path.join(out, "report")

    driver = report_browser.start()
    try:
        seconds = report_browser.open_page(driver, os.path.join(report, "index.html"))
        print(f"overview ready in {seconds:.2f} s")
        console_errors(driver, "overview")
        no_alert(driver, "overview")
        table_rows = driver.execute_script("return document.querySelectorAll('#row-table tbody tr').length")
        check(table_rows == len(rows), f"overview: a table row per result row ({table_rows} of {len(rows)})")
        texts = driver.execute_script("return Array.from(document.querySelectorAll('#row-table td')).map(td => td.textContent)")
        check(XSS_NAME in texts, "overview: the markup scene name shows as text")
        check(QUOTED_SETTING in texts, "overview: the quoted setting shows as text")
        subtitle = driver.find_element("id", "subtitle").text
        check(SPEC_NAME in subtitle, f"overview: the quoted spec name shows as text ({subtitle})")
        check(driver.execute_script("return document.querySelectorAll('main img, #row-table img').length") == 0,
              "overview: no injected element")
        plots = driver.execute_script(
            "return Array.from(document.querySelectorAll('figure.plot')).map(f => "
            "[f.id, f.querySelectorAll('svg path, svg line').length, f.querySelectorAll('svg .mark-symbol path').length])")
        check(len(plots) >= 6, f"overview: the plots are there ({[p[0] for p in plots]})")
        for pid, marks, points in plots:
            check(marks > 10, f"plot {pid}: drawn ({marks} paths and lines)")
            if pid != "plot-stderr":
                check(points > 0, f"plot {pid}: has points ({points})")
        print("overview: table after {} ms, plots after {} ms".format(
            *driver.execute_script("return [document.body.dataset.tableMs, document.body.dataset.plotsMs]")))
        # Hovering a point shows its setting.
        point = driver.find_element("css selector", "#plot-pareto .mark-symbol path")
        ActionChains(driver).move_to_element(point).perform()
        time.sleep(0.3)
        tip = driver.execute_script("const t = document.getElementById('tooltip'); return [t.hidden, t.textContent]")
        check(not tip[0] and "setting: " in tip[1], f"overview: hovering a point shows its setting ({tip[1]})")
        # Sorting by RMSE orders the rows.
        driver.find_element("css selector", "th[data-column='all.rmse']").click()
        order = driver.execute_script(
            "return Array.from(document.querySelectorAll('#row-table tbody tr')).map(tr => +tr.dataset.row)")
        rmse = [rows[i]["all.rmse"] for i in order]
        check(rmse == sorted(rmse), "overview: clicking RMSE sorts the rows")
        driver.find_element("id", "filter").send_keys("motion_blur")
        shown = driver.execute_script("return document.querySelectorAll('#row-table tbody tr').length")
        check(shown == sum(r["effect"] == "motion_blur" for r in rows), f"overview: the filter keeps the motion-blur rows ({shown})")
        png = driver.get_screenshot_as_png()
        check(report_browser.distinct_colours(png) > 50, "overview: the screenshot is not blank")

        for i, row in enumerate(rows):
            if i != quoted and not (row["effect"] == "ao" and row["setting"] == "dx11 taps=8"):
                continue
            page = f"row {i} ({row['effect']})"
            seconds = report_browser.open_page(driver, os.path.join(report, f"row-{i:04d}.html"))
            print(f"{page} ready in {seconds:.2f} s")
            console_errors(driver, page)
            no_alert(driver, page)
            title = driver.find_element("id", "title").text
            check(XSS_NAME in title, f"{page}: the scene name shows as text in the title")
            if i == quoted:
                check(QUOTED_SETTING in title, f"{page}: the quoted setting shows as text")
            check(driver.execute_script("return document.querySelectorAll('main img').length") == 0, f"{page}: no injected element")
            layers = driver.execute_script("return Array.from(document.querySelectorAll('#panels figure')).map(f => f.dataset.layer)")
            expected = {"truth", "shader", "error", "abs-error", "stderr"} | (
                {"heightfield", "flip"} if row["effect"] == "ao" else set())
            check(expected <= set(layers), f"{page}: every picture is there ({layers})")
            drawn = driver.execute_script(
                "return Array.from(document.querySelectorAll('#panels canvas')).map(c => {"
                " const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data; const s = new Set();"
                " for (let k = 0; k < d.length; k += 4) s.add(d[k] << 16 | d[k + 1] << 8 | d[k + 2]); return s.size; })")
            check(all(n > 1 for n in drawn), f"{page}: every picture is drawn ({drawn} colours)")
            canvas = driver.find_element("id", "compare-canvas")
            wipe_mid = canvas.screenshot_as_png
            check(report_browser.distinct_colours(wipe_mid) > 20, f"{page}: the compare view is not blank")
            # The wipe: A = truth, B = error heatmap makes any move of the split visible.
            driver.execute_script("const s = document.getElementById('layer-b'); s.value = 'abs-error';"
                                  "s.dispatchEvent(new Event('change'))")
            wipe_mid = canvas.screenshot_as_png
            driver.execute_script("const w = document.getElementById('wipe'); w.value = 150; w.dispatchEvent(new Event('input'))")
            check(canvas.screenshot_as_png != wipe_mid, f"{page}: moving the wipe slider changes the pixels")
            body = driver.find_element("tag name", "body")
            ActionChains(driver).move_to_element(body).click(driver.find_element("id", "title")).perform()
            ActionChains(driver).send_keys("1").perform()
            shown_a = canvas.screenshot_as_png
            ActionChains(driver).send_keys("2").perform()
            shown_b = canvas.screenshot_as_png
            check(shown_a != shown_b, f"{page}: flipping A/B with the keys changes the pixels")
            ActionChains(driver).send_keys(" ").perform()
            check(canvas.screenshot_as_png == shown_a, f"{page}: space flips back to A")
            check(driver.execute_script("return FXT.viewer.fit * 64 >= 16"), f"{page}: zoom reaches 16x")
            # Readout at a known pixel, through the mouse: an AO row picks a partly occluded one.
            stem = os.path.join(out, "images")
            ao_truth = os.path.join(stem, f"{row['scene_id']}.truth.ao.r0.5.{row['gt.key'][:8]}.exr")
            px, py = 40, 25
            if row["effect"] == "ao":
                px, py = next(xy for xy, v in sorted(exr_pixels(ao_truth).items(), key=lambda kv: (kv[0][1], kv[0][0]))
                              if 0.2 < v["ao.V"] < 0.9 and 4 <= xy[0] < 60)
                print(f"{page}: readout pixel ({px}, {py})")
            fit = driver.execute_script("return FXT.viewer.fit")
            width, height = canvas.size["width"], canvas.size["height"]
            ActionChains(driver).move_to_element_with_offset(
                canvas, int((px + 0.5) * fit - width / 2), int((py + 0.5) * fit - height / 2)).perform()
            where = driver.execute_script("const t = document.getElementById('readout-table'); return [+t.dataset.x, +t.dataset.y]")
            check(where == [px, py], f"{page}: the readout follows the cursor to pixel ({px}, {py}): {where}")
            cell = lambda layer: driver.execute_script(
                f"const r = document.querySelector('#readout-table tr[data-layer=\"{layer}\"] td'); return r && r.textContent")
            if row["effect"] == "ao":
                truth = exr_values(ao_truth, px, py)
                close(cell("truth"), [truth["ao.V"], truth["ao.stderr"]], f"{page}: truth +- stderr")
                shader = exr_values(os.path.join(
                    stem, f"{row['scene_id']}.ao.r{row['radius']:g}.dx11_taps_8.{row['row_key'][:8]}.exr"), px, py)
                close(cell("shader"), [shader["ao.V"]], f"{page}: shader")
                close(cell("error"), [shader["ao.V"] - truth["ao.V"]], f"{page}: error")
            else:
                names = [n for n in os.listdir(stem) if ".truth.mb." in n and n.endswith(".exr")]
                truth = exr_values(os.path.join(stem, names[0]), px, py)
                close(cell("truth"), [truth["mb.R"], truth["mb.G"], truth["mb.B"], truth["mb.stderr"]], f"{page}: truth +- stderr")
            # Zooming keeps the nearest-neighbour look: at 16x one pixel is a 48-px block.
            driver.execute_script("FXT.viewer.setZoom(16, 20, 10)")
            check(driver.execute_script("return document.getElementById('zoom-value').textContent") == "16x", f"{page}: zoom 16x")
            if row["effect"] == "motion_blur":
                driver.execute_script("FXT.viewer.setZoom(1, 0, 0); FXT.viewer.setMode('flip'); FXT.viewer.showB = false; FXT.viewer.draw()")
                before = canvas.screenshot_as_png
                driver.execute_script("const e = document.getElementById('exposure'); e.value = 2; e.dispatchEvent(new Event('input'))")
                check(canvas.screenshot_as_png != before, f"{page}: the exposure control changes the colour shown")
        # The colormap fit against matplotlib's published magma and viridis at 0, 0.5 and 1.
        for name, t, rgb in (("magma", 0.0, (0.001462, 0.000466, 0.013866)), ("magma", 0.5, (0.716387, 0.214982, 0.475290)),
                             ("magma", 1.0, (0.987053, 0.991438, 0.749504)), ("viridis", 0.0, (0.267004, 0.004874, 0.329415)),
                             ("viridis", 0.5, (0.127568, 0.566949, 0.550556)), ("viridis", 1.0, (0.993248, 0.906157, 0.143936))):
            got = driver.execute_script(f"return FXT.colormap('{name}', {t})")
            check(all(abs(g / 255 - e) < 0.03 for g, e in zip(got, rgb)), f"colormap {name}({t}) = {got} near matplotlib's {rgb}")
    finally:
        driver.quit()
    # By default a sweep ends with its report (here every row comes from the store).
    shutil.rmtree(report)
    run("sweep", spec, "-o", out)
    check(os.path.exists(os.path.join(report, "index.html")) and os.path.exists(os.path.join(report, "row-0000.html")),
          "sweep writes the report by default")
    if failures:
        print(f"{len(failures)} checks failed (work folder kept: {work})")
        return 1
    print("all checks passed")
    shutil.rmtree(work)
    return 0


if __name__ == "__main__":
    sys.exit(main())
