// Playwright drives Debian's Chromium (never a downloaded browser) against the release server,
// which it starts on the port `make e2e` picked and stops when the run ends, pass or fail.
import { defineConfig } from "@playwright/test";
import * as fs from "node:fs";
import * as os from "node:os";
import * as path from "node:path";

const port = Number(process.env.CABLEBOT_PORT ?? 18080);
const server = process.env.CABLEBOT_SERVER ?? "../target/release/cablebot";
const siteRoot = process.env.CABLEBOT_SITE_ROOT ?? "../target/site";
// Each run gets its own configuration file, so tests never touch a real robot's settings.
const configDir = fs.mkdtempSync(path.join(os.tmpdir(), "cablebot-e2e-"));

export default defineConfig({
  testDir: "./tests",
  outputDir: "./test-results",
  fullyParallel: false,
  workers: 1,
  retries: 0,
  reporter: [["list"]],
  use: {
    baseURL: `http://127.0.0.1:${port}`,
    trace: "retain-on-failure",
    launchOptions: {
      executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
      // As root Chromium needs --no-sandbox; the rest keep it from calling out to a network it cannot reach.
      args: [
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
      ],
    },
  },
  projects: [
    { name: "phone", use: { viewport: { width: 360, height: 740 }, hasTouch: true, isMobile: true } },
    { name: "tablet", use: { viewport: { width: 1024, height: 768 }, hasTouch: true } },
  ],
  webServer: {
    command: `${server} --addr 127.0.0.1:${port} --site-root ${siteRoot} --config ${configDir}/cablebot.toml`,
    url: `http://127.0.0.1:${port}/`,
    reuseExistingServer: false,
    timeout: 60_000,
    stdout: "ignore",
    stderr: "pipe",
  },
});
