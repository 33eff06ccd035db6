// What the accessibility specs share: axe-core injected into a page, the language chosen by cookie, every block
// and <details> unfolded, screenshots of the screen as a person sees it.
import { expect, test, type APIRequestContext, type Page } from "@playwright/test";
import { waitUntilIdle } from "./helpers";

/** axe-core from end2end/node_modules, at the version package.json pins. */
const AXE = require.resolve("axe-core");

/** WCAG 2.0 and 2.1, levels A and AA. */
export const WCAG_AA = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa"];

export const PAGES = [
  { path: "/", name: "control" },
  { path: "/setup", name: "setup" },
  { path: "/calibration", name: "calibration" },
];

export const LANGUAGES = ["en", "fr"] as const;

/** Every later page load of this browser context is in `language` (the cookie the language switch sets). */
export async function chooseLanguage(page: Page, language: string) {
  await page.context().addCookies([{ name: "i18n_pref_locale", value: language, url: test.info().project.use.baseURL! }]);
}

/** Opens every folded block and every <details>, so the checks see all there is. */
export async function unfoldEverything(page: Page) {
  for (const title of await page.locator('.block-title[aria-expanded="false"]').all()) await title.click();
  await page.evaluate(() => document.querySelectorAll("details").forEach((d) => (d.open = true)));
  await expect(page.locator('.block-title[aria-expanded="false"]')).toHaveCount(0);
}

/** One line per violating element: rule, impact, the element and what axe says is wrong. */
export async function axeViolations(page: Page): Promise<string[]> {
  if (!(await page.evaluate(() => "axe" in window))) await page.addScriptTag({ path: AXE });
  return page.evaluate(async (tags) => {
    // eslint-disable-next-line @typescript-eslint/no-explicit-any
    const axe = (window as any).axe;
    const result = await axe.run(document, { runOnly: { type: "tag", values: tags }, resultTypes: ["violations"] });
    // eslint-disable-next-line @typescript-eslint/no-explicit-any
    return result.violations.flatMap((v: any) =>
      // eslint-disable-next-line @typescript-eslint/no-explicit-any
      v.nodes.map((n: any) => `${v.id} (${v.impact}) ${n.target.join(" ")}: ${n.failureSummary.replace(/\s+/g, " ")}`),
    );
  }, WCAG_AA);
}

/** Scrolls the page (the <main> element, the only part of the screen that scrolls) to `where`. */
export async function scrollMain(page: Page, where: "top" | "bottom") {
  await page.evaluate((where) => {
    const main = document.querySelector("main")!;
    main.scrollTop = where === "top" ? 0 : main.scrollHeight;
  }, where);
}

/** Screenshots of the screen as it is, at the top and at the bottom of the page. */
export async function screens(page: Page, path: (name: string) => string, name: string) {
  await scrollMain(page, "top");
  await page.screenshot({ path: path(`${name}-top`) });
  await scrollMain(page, "bottom");
  await page.screenshot({ path: path(`${name}-bottom`) });
  await scrollMain(page, "top");
}

/** Starts a straight move long enough (≈ 6 s at the default 0.1 m/s) to check a page while it runs. */
export async function startLongMove(request: APIRequestContext) {
  await waitUntilIdle(request);
  const state = await (await request.get("/api/state")).json();
  const far = state.position[0] < 1.5 ? [2.1, 1.9, 0.8] : [0.9, 1.1, 0.8];
  const answer = await request.post("/api/move", { data: { target: far } });
  expect(answer.ok(), await answer.text()).toBeTruthy();
}

/** True while the server says a motion holds the lock. */
export async function moving(request: APIRequestContext): Promise<boolean> {
  return (await (await request.get("/api/state")).json()).motion !== null;
}
