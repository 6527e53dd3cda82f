// The one way the dashboard's tests and bench open Debian's chromium: playwright-core from
// deploy/dashboard-web, the system browser (never a download), headless, with the flags this
// machine needs (no network may be reached; root: no sandbox), in a fresh profile removed at close.
import { createRequire } from "node:module";
import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, "..", "..", "deploy", "dashboard-web", "package.json"));
const { chromium } = require("playwright-core");

/// Returns { context, close }: a browser context whose pages are 1500 x 1100.
export async function openBrowser() {
  const profile = mkdtempSync(path.join(tmpdir(), "scara-dashboard-chromium-"));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: "/usr/bin/chromium",
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
           "--disable-component-update", "--disable-sync"],
    headless: true,
    viewport: { width: 1500, height: 1100 },
  });
  return {
    context,
    close: async () => {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}
