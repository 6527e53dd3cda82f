// Drives the dashboard page in Debian's chromium (playwright-core from deploy/dashboard-web, the
// system browser, no browser download) for tests/dashboard/test_dashboard_page.py:
//   node drive_page.mjs URL OUT_DIR SWAP_TO_ID
// waits for data, checks that every plot has points and that the controller table shows the active
// controller, clicks "swap to" on SWAP_TO_ID, waits for the swap's answer, saves OUT_DIR/dashboard.png,
// starts a new FADSC controller with "start & swap" and waits until it (id 3) is active,
// then waits for the run's end and saves OUT_DIR/dashboard-run.png (the whole run). Prints one JSON
// line with what it saw; exits 1 with the reason when a check fails.
import path from "node:path";

import { openBrowser } from "./browser.mjs";

const [url, outDir, swapTo] = process.argv.slice(2);
const PLOTS = ["plot-q1", "plot-q2", "plot-q3", "plot-q4", "plot-e", "plot-tau", "plot-latency", "plot-misses"];
const seen = {};
const { context: browser, close } = await openBrowser();
let failed = null;
try {
  const page = await browser.newPage();
  const requests = [];
  page.on("request", (r) => requests.push(r.url()));
  await page.goto(url);
  // Data: every plot holds non-null values.
  await page.waitForFunction((ids) => ids.every((id) => Number(document.getElementById(id).dataset.values || 0) > 0),
                             PLOTS, { timeout: 60000 });
  seen.points = await page.evaluate((ids) => Object.fromEntries(ids.map((id) => [id, Number(document.getElementById(id).dataset.points)])), PLOTS);
  // The misses, by source: the table's rows and the timeline's series.
  seen.miss_sources = await page.$$eval("#miss-sources tbody tr", (rows) => rows.map((r) => [...r.children].map((c) => c.textContent)));
  seen.miss_series = await page.$$eval("#plot-misses .u-legend .u-label", (labels) => labels.map((l) => l.textContent));
  // The controller table shows the active controller.
  await page.waitForSelector("#controllers tr.active", { timeout: 30000 });
  seen.active_row = await page.$eval("#controllers tr.active", (tr) => ({ id: Number(tr.dataset.id), state: tr.dataset.state }));
  if (seen.active_row.state !== "active") throw new Error(`the active row says ${seen.active_row.state}`);
  // Requests deploy/swap refuses are refused on the page with deploy/swap's own reason (the page's
  // swap() is the one its buttons call).
  seen.refusals = {};
  for (const [what, request, words] of [["id 7", { to_id: 7 }, "no running controller has that id"],
                                        ["law pid", { to: "pid" }, "not a registered control law"]]) {
    await page.evaluate(([r, w]) => swap(r, w), [request, what]);
    await page.waitForFunction(() => /done|refused/.test(document.getElementById("swap-message").className),
                               null, { timeout: 60000 });
    const text = await page.$eval("#swap-message", (d) => d.className + ": " + d.textContent);
    seen.refusals[what] = text;
    if (!text.startsWith("message refused") || !text.includes(words)) throw new Error(`${what}: the page showed '${text}'`);
  }
  // Swap to the standby.
  const button = `#controllers button.swap-to[data-id="${swapTo}"]`;
  await page.waitForSelector(button, { timeout: 30000 });
  await page.click(button);
  await page.waitForFunction(() => /done|refused/.test(document.getElementById("swap-message").className),
                             null, { timeout: 90000 });
  seen.swap_message = await page.$eval("#swap-message", (d) => d.textContent);
  seen.swap_ok = await page.$eval("#swap-message", (d) => d.classList.contains("done"));
  await page.waitForSelector(`#controllers tr.active[data-id="${swapTo}"]`, { timeout: 30000 });
  await page.screenshot({ path: path.join(outDir, "dashboard.png") });
  // Start a new FADSC controller and swap to it (deploy/swap --to fadsc): it gets the next id, and
  // the launcher stops the old active once the blend is over.
  await page.selectOption("#law", "fadsc");
  await page.click("#start-law");
  await page.waitForFunction(() => /done|refused/.test(document.getElementById("swap-message").className),
                             null, { timeout: 120000 });
  seen.start_message = await page.$eval("#swap-message", (d) => d.textContent);
  seen.start_ok = await page.$eval("#swap-message", (d) => d.classList.contains("done"));
  if (!seen.start_ok) throw new Error(`start & swap: ${seen.start_message}`);
  await page.waitForSelector(`#controllers tr.active[data-id="3"]`, { timeout: 30000 });
  // After the run: the whole run from report.json and trace.csv.
  await page.waitForFunction(() => document.body.dataset.phase === "ended", null, { timeout: 180000 });
  seen.run_state = await page.$eval("#run-state", (s) => s.textContent);
  seen.whole_run_points = await page.evaluate((ids) => Object.fromEntries(ids.map((id) => [id, Number(document.getElementById(id).dataset.points)])), PLOTS);
  seen.events = await page.$$eval("#events tr.event", (rows) => rows.map((r) => r.textContent));
  await page.screenshot({ path: path.join(outDir, "dashboard-run.png") });
  seen.off_host_requests = requests.filter((r) => !r.startsWith(url));
} catch (error) {
  failed = String(error && error.message ? error.message : error);
} finally {
  await close();
}
console.log(JSON.stringify({ ok: failed === null, failed, ...seen }));
process.exit(failed === null ? 0 : 1);
