// Playwright drives Debian's Chromium (never a downloaded browser) against the release servers, which it starts
// on the ports `make e2e` picked (helpers.ts names each) and stops when the run ends.
import { defineConfig } from "@playwright/test";
import * as fs from "node:fs";
import * as os from "node:os";
import * as path from "node:path";
import { LIMIT_PORT, PIN_PORT, PORT, SIM_PHONE_PORT, TEACHER_PIN, TLS_HTTP_PORT, TLS_PORT } from "./tests/helpers";

const port = PORT;
const server = process.env.CABLEBOT_SERVER ?? "../target/release/cablebot";
const siteRoot = process.env.CABLEBOT_SITE_ROOT ?? "../target/site";
// Each run gets its own configuration file, so tests never touch a real robot's settings.
const configDir = fs.mkdtempSync(path.join(os.tmpdir(), "cablebot-e2e-"));
for (const name of ["pin", "limit"]) {
  fs.writeFileSync(path.join(configDir, `${name}.toml`), `teacher_pin = "${TEACHER_PIN}"\n`);
}
fs.writeFileSync(path.join(configDir, "tls.toml"), `tls = true\nallowed_hosts = ["cablebot.test"]\n`);
const serve = (at: number, config: string, more = "") => ({
  command: `${server} --addr 127.0.0.1:${at} --site-root ${siteRoot} --config ${configDir}/${config}${more}`,
  url: `http://127.0.0.1:${at}/`,
  reuseExistingServer: false,
  timeout: 60_000,
  stdout: "ignore" as const,
  stderr: "pipe" as const,
});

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
  // All but the last start without the simulator's virtual phone, so that a test's phone page can take the
  // platform; the last is as `make run` serves it.
  webServer: [
    serve(port, "cablebot.toml", " --sim-phone false"),
    serve(PIN_PORT, "pin.toml", " --sim-phone false"),
    serve(LIMIT_PORT, "limit.toml", " --sim-phone false"),
    serve(TLS_HTTP_PORT, "tls.toml", ` --sim-phone false --tls-addr 127.0.0.1:${TLS_PORT}`),
    serve(SIM_PHONE_PORT, "sim-phone.toml", " --sim-phone true"),
  ],
});
