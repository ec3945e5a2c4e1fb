#!/usr/bin/python3
"""The studio in a real browser: Debian's headless chromium through chromium-driver and selenium.

    browser_test.py SS_STUDIO ANALOGY_RENDER SOURCE_DIR [--screenshots DIR]

Loads the page, checks that a model is drawn on the canvas, uploads a drawing, drags the ellipse's
centre handle (the overlay's green outline must move as far, the atlas must change), orbits (previews
at the preview size, then the full size), changes an option, exports the PNG, the atlas and a
turntable, and checks that the PNG is byte for byte what analogy_render writes for the same
settings and that exported atlas, and the turntable's frames analogy_render --frames --orbit's
(through H.264, so within a PSNR bound). The console must hold no error. The machine's network is closed: chromium runs with
its background services off and a fresh profile.
"""
import argparse
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
import stylespheres as ss  # PYTHONPATH=<build>/python, set by CTest
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from studio_server import Studio, flags_for, wait_for  # noqa: E402

CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                  "--disable-component-update", "--disable-sync", "--no-first-run", "--window-size=1400,1300"]

# Pixels of a canvas or image that differ from its corner (the paper), and the centroid of the
# middle of the pure green ones' bounding box (draw_overlay's fitted outline, RGB (0, 220, 0)).
PIXEL_STATS_JS = """
const [source, width, height] = arguments;
const c = document.createElement('canvas');
c.width = width; c.height = height;
const g = c.getContext('2d');
g.drawImage(source, 0, 0, width, height);
const d = g.getImageData(0, 0, width, height).data;
let inked = 0, green = 0, x0 = width, x1 = 0, y0 = height, y1 = 0;
const paper = [d[0], d[1], d[2]];
for (let i = 0; i < d.length; i += 4) {
  if (Math.abs(d[i] - paper[0]) + Math.abs(d[i + 1] - paper[1]) + Math.abs(d[i + 2] - paper[2]) > 60) inked++;
  if (d[i + 1] > 180 && d[i] < 80 && d[i + 2] < 80) {
    const p = i / 4, x = p % width, y = Math.floor(p / width);
    green++; x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
  }
}
return {share: inked / (width * height), green, gx: (x0 + x1) / 2, gy: (y0 + y1) / 2};
"""


class Checks:
    def __init__(self):
        self.passed = self.failed = 0

    def __call__(self, ok, what):
        print(("ok   " if ok else "FAIL ") + what, flush=True)
        if ok:
            self.passed += 1
        else:
            self.failed += 1
        return ok


def browser(download_dir):
    options = webdriver.ChromeOptions()
    for flag in CHROMIUM_FLAGS:
        options.add_argument(flag)
    options.add_argument("--user-data-dir=" + tempfile.mkdtemp(prefix="studio_chromium_"))
    options.binary_location = "/usr/bin/chromium"
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)
    driver.execute_cdp_cmd("Browser.setDownloadBehavior", {"behavior": "allow", "downloadPath": download_dir})
    driver.set_script_timeout(60)
    return driver


def idle(driver, timeout=120):
    wait_for(lambda: driver.execute_script("return window.studio && !window.studio.busy()"), timeout, "the page to be idle")


def canvas_stats(driver):
    return driver.execute_script(PIXEL_STATS_JS + "", driver.find_element(By.ID, "view"),
                                 *driver.execute_script("const v = document.getElementById('view'); return [v.width, v.height];"))


def overlay_stats(driver):
    wait_for(lambda: driver.execute_script("const i = document.getElementById('overlay-image'); return i.complete && i.naturalWidth > 0"),
             30, "the overlay image")
    size = driver.execute_script("const i = document.getElementById('overlay-image'); return [i.naturalWidth, i.naturalHeight];")
    return driver.execute_script(PIXEL_STATS_JS, driver.find_element(By.ID, "overlay-image"), *size), size


def downloaded(folder, count, timeout=60):
    def done():
        names = [n for n in os.listdir(folder) if not n.endswith(".crdownload")]
        return sorted(names) if len(names) >= count else None
    return wait_for(done, timeout, f"{count} downloaded files")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("studio")
    ap.add_argument("analogy_render")
    ap.add_argument("source")
    ap.add_argument("--screenshots", default="")
    args = ap.parse_args()
    args.source = os.path.abspath(args.source)
    check = Checks()
    downloads = tempfile.mkdtemp(prefix="studio_downloads_")
    shots = args.screenshots
    if shots:
        os.makedirs(shots, exist_ok=True)

    with Studio(args.studio) as studio:
        driver = browser(downloads)
        try:
            # Load: the bundled mesh in the bundled style.
            driver.get(studio.url)
            wait_for(lambda: driver.execute_script("return window.studio && window.studio.view.stats.views > 0"), 60, "the first view")
            idle(driver)
            first = canvas_stats(driver)
            check(0.03 < first["share"] < 0.9, f"a model is drawn on the canvas at first load ({first['share']:.1%} of it inked)")
            if shots:
                driver.save_screenshot(os.path.join(shots, "studio_first_load.png"))

            # Upload a drawing: it is calibrated, its overlay shown, the atlas and the view follow.
            views = driver.execute_script("return window.studio.view.stats.views")
            drawing = os.path.join(args.source, "data", "drawings", "abredvik_pencil.png")
            driver.find_element(By.ID, "drawing-input").send_keys(drawing)
            wait_for(lambda: driver.execute_script("return window.studio.calibration.drawing !== null"), 60, "the calibration")
            wait_for(lambda: driver.execute_script("return window.studio.view.stats.views") > views, 60, "the view after the upload")
            idle(driver)
            d0 = driver.execute_script("return window.studio.calibration.drawing")
            check(d0["found"], f"the drawing's sphere is found (centre {d0['ellipse']['cx']:.1f}, {d0['ellipse']['cy']:.1f})")
            before, size = overlay_stats(driver)
            check(before["green"] > 100, f"the overlay shows the fitted outline ({before['green']} green pixels)")

            # Drag the centre handle: the ellipse, the overlay's outline and the atlas move with it.
            atlas0 = driver.execute_script("return document.getElementById('atlas-image').src")
            scale = driver.execute_script("return window.studio.calibration.unitsPerPixel()")
            handle = driver.find_element(By.ID, "handle-centre")
            ActionChains(driver).click_and_hold(handle).move_by_offset(6, 3).move_by_offset(6, 3).release().perform()
            wait_for(lambda: driver.execute_script("return window.studio.calibration.drawing.corrected"), 60, "the corrected ellipse")
            idle(driver)
            d1 = driver.execute_script("return window.studio.calibration.drawing")
            moved = (d1["ellipse"]["cx"] - d0["ellipse"]["cx"], d1["ellipse"]["cy"] - d0["ellipse"]["cy"])
            expected = (12 * scale, 6 * scale)
            check(abs(moved[0] - expected[0]) < 2 * scale + 0.5 and abs(moved[1] - expected[1]) < 2 * scale + 0.5,
                  f"the ellipse moved with the handle: ({moved[0]:.1f}, {moved[1]:.1f}) drawing px for ({expected[0]:.1f}, {expected[1]:.1f})")
            after, _ = overlay_stats(driver)
            k = size[0] / d0["width"]  # overlay px per drawing px
            shift = (after["gx"] - before["gx"], after["gy"] - before["gy"])
            check(abs(shift[0] - moved[0] * k) < 3 and abs(shift[1] - moved[1] * k) < 3,
                  f"the overlay's outline moved as far: ({shift[0]:.1f}, {shift[1]:.1f}) overlay px for "
                  f"({moved[0] * k:.1f}, {moved[1] * k:.1f})")
            atlas1 = driver.execute_script("return document.getElementById('atlas-image').src")
            check(atlas1 != atlas0, "the atlas followed (reloaded after the correction)")

            # Orbit: previews at the preview size while dragging, the full size on release.
            canvas = driver.find_element(By.ID, "view")
            chain = ActionChains(driver).click_and_hold(canvas)
            for _ in range(8):
                chain = chain.move_by_offset(-10, -3).pause(0.15)
            chain.release().perform()
            idle(driver)
            stats = driver.execute_script("return window.studio.view.stats")
            camera = driver.execute_script("return window.studio.settings().camera")
            check(stats["previews"] >= 1 and stats["lastPreview"]["width"] == 400,
                  f"previews while orbiting: {stats['previews']}, the last {stats['lastPreview'] and stats['lastPreview']['width']} px wide")
            check(stats["last"]["purpose"] == "view" and stats["last"]["width"] == 800,
                  f"full resolution on release ({stats['last']['width']} px)")
            check(abs(camera["azimuth"] - 40) < 1 and abs(camera["elevation"] + 12) < 1,
                  f"the camera orbited to azimuth {camera['azimuth']}, elevation {camera['elevation']}")
            orbited = canvas_stats(driver)
            check(0.03 < orbited["share"] < 0.9, f"a model is drawn after orbiting ({orbited['share']:.1%} inked)")

            # Change an option through its generated control.
            views = stats["views"]
            field = driver.find_element(By.ID, "opt-synth-tone_weight")
            field.clear()
            field.send_keys("1\t")
            wait_for(lambda: driver.execute_script("return window.studio.view.stats.views") > views, 60, "the view after the change")
            idle(driver)
            settings = driver.execute_script("return window.studio.settings()")
            check(settings["synth"]["tone_weight"] == 1, "the tone_weight control set synth.tone_weight = 1")

            # The side-by-side panels, full-flann with its progress bar.
            driver.find_element(By.ID, "compare-run").click()
            wait_for(lambda: driver.execute_script("return window.studio.compare.busy()"), 10, "the comparison to start")
            idle(driver, timeout=300)
            drawn = driver.execute_script(
                "return [...document.querySelectorAll('#panels canvas')].map(c => Number(c.dataset.drawn || 0))")
            bar = driver.execute_script("return document.getElementById('flann-progress').value")
            check(drawn == [1, 1, 1, 1] and bar == 1, f"four panels drawn {drawn}, full-flann's bar at {bar}")
            if shots:
                driver.save_screenshot(os.path.join(shots, "studio_after_edits.png"))
                panel = driver.find_element(By.ID, "compare-panel")
                driver.execute_script("arguments[0].scrollIntoView()", panel)
                panel.screenshot(os.path.join(shots, "studio_panels.png"))

            # Export the PNG and the atlas; the PNG is analogy_render's for these settings and atlas.
            driver.find_element(By.ID, "export-png").click()
            png_name = downloaded(downloads, 1)[0]
            driver.find_element(By.ID, "export-atlas").click()
            names = downloaded(downloads, 3)
            json_name = next(n for n in names if n.endswith(".json"))
            # A drawing's atlas names its paper sample beside the PNG: the page saves it too.
            paper_name = json.load(open(os.path.join(downloads, json_name))).get("paper_sample", {}).get("image")
            if paper_name:
                names = downloaded(downloads, 4)
                check(paper_name in names, f"the atlas's paper sample {paper_name} is saved beside it")
            exported = json.load(open(os.path.join(downloads, json_name)))
            kinds = exported.get("surroundings", {}).get("kind", [])
            check(exported["studio"]["corrected"] and len(kinds) == 72 and exported["surroundings_found"],
                  f"the corrected atlas carries the surroundings read around its rim ({kinds.count('outline')} outline, "
                  f"{kinds.count('paper')} paper, {72 - kinds.count('outline') - kinds.count('paper')} other sectors)")
            exported_png = os.path.join(downloads, png_name)
            out = os.path.join(tempfile.mkdtemp(prefix="studio_reference_"), "reference.png")
            info = driver.execute_script("return window.studio.info")
            cmd = [args.analogy_render, "--style", os.path.join(downloads, json_name), "--mesh",
                   os.path.join(args.source, "data", "meshes", "bunny.obj"), "--out", out, "--quiet", *flags_for(info, settings)]
            subprocess.run(cmd, check=True, capture_output=True, text=True)
            same = hashlib.sha256(open(exported_png, "rb").read()).hexdigest() == hashlib.sha256(open(out, "rb").read()).hexdigest()
            check(same, f"the exported {png_name} equals analogy_render's output byte for byte ({len(cmd)} arguments)")

            # Export a turntable: its frames are analogy_render --frames --orbit's, through H.264.
            for key, value in (("turntable-frames", "4"), ("turntable-degrees", "20")):
                field = driver.find_element(By.ID, key)
                field.clear()
                field.send_keys(value)
            driver.find_element(By.ID, "export-turntable").click()
            mp4_name = next(n for n in downloaded(downloads, len(names) + 1, timeout=300) if n.endswith(".mp4"))
            idle(driver)
            frames = ss.read_video(os.path.join(downloads, mp4_name))
            pattern = os.path.join(os.path.dirname(out), "turn_%02d.png")
            cmd = [args.analogy_render, "--style", os.path.join(downloads, json_name), "--mesh",
                   os.path.join(args.source, "data", "meshes", "bunny.obj"), "--out", pattern, "--quiet",
                   "--frames", "4", "--orbit", "20", *flags_for(info, settings)]
            subprocess.run(cmd, check=True, capture_output=True, text=True)
            psnr = []
            for i, frame in enumerate(frames):
                want = ss.read_image(pattern % i).astype(np.float64)
                mse = np.mean((frame.astype(np.float64) - want) ** 2)
                psnr.append(10 * np.log10(255 ** 2 / max(mse, 1e-12)))
            moved = len(frames) == 4 and np.mean(np.abs(frames[0].astype(int) - frames[3].astype(int))) > 0.5
            check(len(frames) == 4 and min(psnr) > 30 and moved,
                  f"the turntable {mp4_name}: {len(frames)} frames, PSNR against analogy_render --frames 4 --orbit 20 "
                  f"from {min(psnr or [0]):.1f} dB, the model turning")

            # No errors in the console, first to last.
            errors = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
            check(not errors, "no console errors" + ("" if not errors else f": {errors}"))
        finally:
            driver.quit()
        check(studio.alive(), "the server is still running")
    check(studio.exit_code == 5, f"SIGTERM stops the server with exit code 5 (got {studio.exit_code})")
    check(not os.path.exists(studio.work), "the working folder is removed on exit")
    shutil.rmtree(downloads, ignore_errors=True)
    print(f"{check.passed} passed, {check.failed} failed")
    return 1 if check.failed else 0


if __name__ == "__main__":
    sys.exit(main())
