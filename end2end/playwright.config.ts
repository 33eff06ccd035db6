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

// Each spec runs where it means something. One about what the screen's size changes (layout, touch targets, what
// STOP covers, what axe sees, Tab stops in sight) runs at phone and at tablet size; one about behaviour
// (the API behind a button, the words in French, the program editor, the security checks) runs once, at phone size,
// the harder of the two. Every spec must say which, and why: a new one that does not stops the run.
const BOTH_SIZES = "phone and tablet";
const PHONE_ONLY = "phone only";
const SIZES: Record<string, [typeof BOTH_SIZES | typeof PHONE_ONLY, string]> = {
  "accessibility": [BOTH_SIZES, "axe judges contrast and what is hidden as each viewport lays the blocks out"],
  "align": [PHONE_ONLY, "the align run and the obstacle stop: the server's behaviour behind two buttons"],
  "calibration-procedure": [PHONE_ONLY, "the self-calibration's steps and numbers, the same at any width"],
  "calibration": [PHONE_ONLY, "run, stop and zero a coil: what the buttons do and the colours say"],
  "challenge": [PHONE_ONLY, "the challenge's rounds, table, chart and CSV: behaviour and data"],
  "control": [PHONE_ONLY, "jog, go to, preview, saved positions, STOP, busy: what each control does"],
  "cross-site": [PHONE_ONLY, "a security check on the server's answers and the page's policy"],
  "estop-room": [BOTH_SIZES, "nothing under STOP is a question of layout, at 320 and 360 px and at 1024 px"],
  "french": [PHONE_ONLY, "the server's codes worded in French: words, not layout"],
  "hold": [PHONE_ONLY, "hold-to-jog's heartbeats and release: behaviour of a pressed button"],
  "https": [PHONE_ONLY, "the secure context and its words for a phone: a protocol check"],
  "join": [PHONE_ONLY, "the addresses listed, as the server printed them"],
  "language": [PHONE_ONLY, "the language switch and its memory: words, not layout"],
  "lazy-blocks": [PHONE_ONLY, "which chunk is fetched when, and the retry: the bundle's behaviour"],
  "load": [PHONE_ONLY, "STOP without the bundle and the cache: a phone's network, not its width"],
  "motion-curves": [BOTH_SIZES, "three plots stacked on a phone and side by side on a tablet: what each draws, read, and axe on them"],
  "pages": [BOTH_SIZES, "the shell as each size shows it: no sideways scroll, the folded blocks, screenshots"],
  "picture-words": [PHONE_ONLY, "the picture's sentences and when they change: words, the same at any width"],
  "platform": [PHONE_ONLY, "the platform phone's stream, refusals and obstacle stop: behaviour"],
  "programs": [PHONE_ONLY, "the program editor's semantics and runs"],
  "session": [PHONE_ONLY, "who may move the robot: the PIN, viewers, handing over"],
  "setup": [PHONE_ONLY, "trilateration and its named refusals: numbers"],
  "step-programs": [BOTH_SIZES, "the step editor's rows, the one list and the run's panel: laid out by the width"],
  "touch-keyboard": [BOTH_SIZES, "touch targets on a phone; Tab stops visible on screen at each size"],
  "trilateration-one-height": [PHONE_ONLY, "a solve under one typed height: numbers"],
  "trilateration-report": [PHONE_ONLY, "residuals, sensitivities and warnings: numbers"],
  "workspace": [PHONE_ONLY, "the map's cells, by index, against the statics: numbers (accessibility's screens show it at each size)"],
};
const specs = fs.readdirSync(path.join(__dirname, "tests")).filter((name) => name.endsWith(".spec.ts"));
const unsorted = specs.map((name) => name.replace(/\.spec\.ts$/, "")).filter((name) => !(name in SIZES));
if (unsorted.length > 0) {
  throw new Error(`say in playwright.config.ts's SIZES at which sizes these specs run, and why: ${unsorted.join(", ")}`);
}
const atBothSizes = Object.keys(SIZES).filter((name) => SIZES[name][0] === BOTH_SIZES).map((name) => `${name}.spec.ts`);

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
    { name: "tablet", testMatch: atBothSizes, use: { viewport: { width: 1024, height: 768 }, hasTouch: true } },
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
