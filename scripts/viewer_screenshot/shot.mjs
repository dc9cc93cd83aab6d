// Opens index.html (the rerun web viewer on default.mcap), waits for the recording, seeks to
// argv[2] seconds, hides the side panels and writes the screenshot argv[3]; argv[4] is the page.
import { chromium } from "playwright-core";
const browser = await chromium.launch({ executablePath: "/usr/bin/chromium",
  args: ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"] });
const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
await page.goto(process.argv[4] ?? "http://127.0.0.1:8765/index.html");
await page.waitForFunction(() => document.title === "started", null, { timeout: 120000 });
await page.waitForFunction(() => { const v = window.viewer; const r = v.get_active_recording_id(); return r && v.get_active_timeline(r); }, null, { timeout: 120000, polling: 500 });
await page.waitForTimeout(8000);
const t = Number(process.argv[2] ?? 18);
await page.evaluate((t) => { const v = window.viewer; const r = v.get_active_recording_id(); const tl = v.get_active_timeline(r);
  v.set_playing(r, false); v.set_current_time(r, tl, t * 1e9);
  v.override_panel_state("blueprint", "hidden"); v.override_panel_state("selection", "hidden"); }, t);
await page.waitForTimeout(8000);
await page.screenshot({ path: process.argv[3] ?? "/tmp/rr/shot.png" });
await browser.close();
