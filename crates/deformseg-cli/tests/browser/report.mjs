// Drives a deformseg HTML report in headless Chromium and checks what a person would:
// no console errors, a drawn mesh, the slider moving the frame and the timeline marker,
// a click on a segment row jumping to it, a glTF's clips named. Saves screenshots. Prints one JSON line.
// Usage: node report.mjs REPORT.html OUT_DIR
import { chromium } from "playwright-core";
import { pathToFileURL } from "node:url";
import path from "node:path";

const [report, out] = process.argv.slice(2);
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  args: ["--no-sandbox", "--disable-gpu", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"],
});
const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
const errors = [];
page.on("console", m => { if (m.type() === "error") errors.push(m.text()); });
page.on("pageerror", e => errors.push(String(e)));
page.on("request", r => { if (!r.url().startsWith("file:") && !r.url().startsWith("data:")) errors.push(`network request: ${r.url()}`); });
await page.goto(pathToFileURL(path.resolve(report)).href);
await page.waitForFunction(() => window.deformseg && window.deformseg.ready, null, { timeout: 30000 });

// The canvas shows something: many distinct colours, not one flat colour.
const colours = async () => page.evaluate(() => {
  const c = document.getElementById("viewer");
  const g = document.createElement("canvas");
  g.width = c.width; g.height = c.height;
  const ctx = g.getContext("2d"); ctx.drawImage(c, 0, 0);
  const d = ctx.getImageData(0, 0, g.width, g.height).data;
  const seen = new Set(); let differing = 0;
  const background = [d[0], d[1], d[2]].join();
  for (let i = 0; i < d.length; i += 4 * 7) {
    const key = [d[i], d[i + 1], d[i + 2]].join();
    seen.add(key); if (key !== background) differing++;
  }
  return { distinct: seen.size, differing, hash: [...seen].sort().join("|").length + ":" + differing };
});
const first = await colours();
await page.screenshot({ path: path.join(out, "report-start.png"), fullPage: true });

const before = await page.evaluate(() => ({ frame: window.deformseg.state.frame, marker: window.deformseg.state.markerX, label: document.getElementById("frame-label").textContent }));
const target = await page.evaluate(() => Math.floor(window.deformseg.data.frames * 0.6));
await page.locator("#frame").fill(String(target));
const afterSlider = await page.evaluate(() => ({ frame: window.deformseg.state.frame, marker: window.deformseg.state.markerX, label: document.getElementById("frame-label").textContent }));
const second = await colours();
await page.screenshot({ path: path.join(out, "report-slider.png"), fullPage: true });

const rows = await page.locator("#segments tbody tr").count();
const row = Math.min(2, rows - 1);
const rowStart = Number(await page.locator("#segments tbody tr").nth(row).getAttribute("data-start"));
await page.locator("#segments tbody tr").nth(row).click();
const afterClick = await page.evaluate(() => window.deformseg.state.frame);

// A glTF's clips: the frame's label names the clip it lies in, the table's last column is
// the clip each segment begins in.
const clipsNamed = await page.evaluate(() => {
  const d = window.deformseg.data, frame = window.deformseg.state.frame;
  if (!(d.clips || []).length) return true;
  const clip = d.clips.find(c => c.first <= frame && frame <= c.last);
  return document.getElementById("frame-label").textContent.includes(clip.name)
    && document.getElementById("last-column").textContent === "clip at first";
});

await page.selectOption("#colour", "strain");
const strainView = await colours();
await page.screenshot({ path: path.join(out, "report-strain.png"), fullPage: true });
await browser.close();

const checks = {
  noConsoleErrors: errors.length === 0,
  meshDrawn: first.distinct > 20 && first.differing > 100,
  sliderMovesFrame: afterSlider.frame === target && afterSlider.label !== before.label,
  sliderMovesMarker: afterSlider.marker !== before.marker,
  sliderChangesPicture: second.hash !== first.hash,
  rowJumps: afterClick === rowStart,
  strainColouring: strainView.hash !== second.hash,
  clipsNamed,
};
console.log(JSON.stringify({ checks, errors, first, second, rows, rowStart, afterClick }));
process.exit(Object.values(checks).every(Boolean) ? 0 : 1);
