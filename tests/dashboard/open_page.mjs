// Opens the dashboard page in Debian's headless chromium (playwright-core) and keeps it open, live,
// until the page says the run ended (its whole-run view is loaded) or TIMEOUT_S passed:
//   node open_page.mjs URL TIMEOUT_S
// Used where the page must be open during a run: tests/dashboard (a realtime run loses no sample
// with the page open) and bench/dashboard (the loop's p50 with and without it). Prints one JSON line:
// ok, whether data arrived, the phase reached, the points of each plot at the end.
import path from "node:path";

import { openBrowser } from "./browser.mjs";

const [url, timeoutS] = process.argv.slice(2);
const { context: browser, close } = await openBrowser();
const result = { ok: false };
try {
  const page = await browser.newPage();
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.phase === "live" || document.body.dataset.phase === "ended",
                             null, { timeout: Number(timeoutS) * 1000 });
  result.live = true;
  await page.waitForFunction(() => document.body.dataset.phase === "ended", null, { timeout: Number(timeoutS) * 1000 });
  result.phase = "ended";
  result.points = await page.evaluate(() => Object.fromEntries([...document.querySelectorAll(".plot")].map(
    (d) => [d.id, Number(d.dataset.points || 0)])));
  result.ok = true;
} catch (error) {
  result.failed = String(error && error.message ? error.message : error);
} finally {
  await close();
}
console.log(JSON.stringify(result));
process.exit(result.ok ? 0 : 1);
