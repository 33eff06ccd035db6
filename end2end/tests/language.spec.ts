// French and English: the switch changes every label, is remembered, and a first visit follows the browser.
import { expect, test, type Page } from "@playwright/test";
import * as fs from "node:fs";
import * as path from "node:path";
import { open, shot } from "./helpers";

/** Every text of a locale file, placeholders (`{{ n }}`) cut out. */
function texts(language: string): string[] {
  const file = path.resolve(__dirname, `../../app/locales/${language}.json`);
  const out: string[] = [];
  const walk = (value: unknown) => {
    if (typeof value === "string") out.push(...value.split(/\{\{[^}]*\}\}/));
    else if (value && typeof value === "object") Object.values(value).forEach(walk);
  };
  walk(JSON.parse(fs.readFileSync(file, "utf8")));
  return out;
}

const wordsOf = (text: string) => text.match(/[A-Za-zÀ-ÿ'’]+/g) ?? [];
/** The words of the English texts that no French text uses (4 letters or more: not "A", "mm", "x"). */
const frenchWords = new Set(texts("fr").flatMap(wordsOf));
const englishOnly = new Set(
  texts("en")
    .flatMap(wordsOf)
    .filter((word) => word.length >= 4 && !frenchWords.has(word)),
);

/** The English words left in what the page shows. */
async function englishLeft(page: Page): Promise<string[]> {
  const shown = wordsOf(await page.locator("body").innerText());
  return [...new Set(shown.filter((word) => englishOnly.has(word)))];
}

const english = ["Status", "Picture", "Go to", "Jog", "One coil", "Saved positions", "Save!", "Control", "Setup", "Calibration"];
const french = ["État", "Vue du robot", "Aller à", "Pas à pas", "Une bobine", "Positions enregistrées", "Enregistrer !", "Pilotage", "Installation", "Étalonnage"];

test("the language switch changes every label, and the choice is remembered", async ({ page }, info) => {
  await open(page, "/");
  for (const label of english) await expect(page.getByText(label, { exact: true }).first()).toBeVisible();
  await page.getByRole("button", { name: "Passer en français" }).click();
  await expect(page.locator("html")).toHaveAttribute("lang", "fr");
  for (const label of french) await expect(page.getByText(label, { exact: true }).first()).toBeVisible();
  // No English label is left on the page.
  const body = (await page.locator("body").innerText()).split("\n").map((line) => line.trim());
  for (const label of english.filter((l) => !french.includes(l))) expect(body).not.toContain(label);
  await page.screenshot({ path: shot(info.project.name, "control-fr"), fullPage: true });

  expect(englishOnly.size, "English words to look for").toBeGreaterThan(200);
  for (const page_path of ["/setup", "/calibration"]) {
    await open(page, page_path);
    await expect(page.locator("html")).toHaveAttribute("lang", "fr");
    // Every block unfolded, so that all their texts are on the page.
    for (const folded of await page.locator("section.block.folded button.block-title").all()) await folded.click();
    await expect(page.locator("section.block.folded")).toHaveCount(0);
    expect(await englishLeft(page), `English on ${page_path}`).toEqual([]);
    await page.screenshot({ path: shot(info.project.name, `${page_path.slice(1)}-fr`), fullPage: true });
  }
  await open(page, "/");
  await expect(page.getByRole("heading", { level: 1 })).toHaveText("Pilotage");
  await page.getByRole("button", { name: "Switch to English" }).click();
  await expect(page.getByRole("heading", { level: 1 })).toHaveText("Control");
});

test("a first visit from a French browser is in French", async ({ browser }) => {
  const context = await browser.newContext({ locale: "fr-FR", extraHTTPHeaders: { "Accept-Language": "fr-FR,fr;q=0.9" } });
  const page = await context.newPage();
  await page.goto("/setup");
  await expect(page.getByRole("heading", { level: 1 })).toHaveText("Installation");
  await context.close();
});

/** The paths of the texts files (`/texts/<language>.<hash>.json`) the page asks for, as it asks. */
function textRequests(page: Page): string[] {
  const asked: string[] = [];
  page.on("request", (request) => {
    const { pathname } = new URL(request.url());
    if (pathname.startsWith("/texts/")) asked.push(pathname);
  });
  return asked;
}
const language = (pathname: string) => pathname.replace(/^\/texts\/([a-z]+)\..*$/, "$1");

for (const [first, other, switchName, otherHeading] of [
  ["en", "fr", "Passer en français", "Pilotage"],
  ["fr", "en", "Switch to English", "Control"],
] as const) {
  test(`an ${first} page's first load fetches no ${other} texts; the first switch fetches them once, later ones never`, async ({ browser }) => {
    const accept = first === "fr" ? "fr-FR,fr;q=0.9" : "en-GB,en;q=0.9";
    const context = await browser.newContext({ locale: accept.slice(0, 5), extraHTTPHeaders: { "Accept-Language": accept } });
    const page = await context.newPage();
    const asked = textRequests(page);
    await open(page, "/", { folded: true });
    await expect(page.locator("html")).toHaveAttribute("lang", first);
    expect(asked.map(language)).toEqual([first]);
    // Neither language's texts are in the bundle's main module any more: they come as those files.
    const wasm = await page.locator('link[rel="preload"][as="fetch"][type="application/wasm"]').getAttribute("href");
    const module = await page.evaluate(async (url) => {
      const bytes = new Uint8Array(await (await fetch(url!)).arrayBuffer());
      return new TextDecoder("latin1").decode(bytes);
    }, wasm);
    for (const text of ["Carte de l'espace de travail", "Least tension", "Tension minimale"]) {
      expect(module.includes(text), `"${text}" in the main module`).toBe(false);
    }

    await page.getByRole("button", { name: switchName }).click();
    await expect(page.locator("html")).toHaveAttribute("lang", other);
    await expect(page.getByRole("heading", { level: 1 })).toHaveText(otherHeading);
    expect(asked.map(language)).toEqual([first, other]);
    // Both languages are in the page now: switching again, even with the network gone, fetches nothing.
    await context.setOffline(true);
    for (const lang of [first, other, first]) {
      await page.locator("button.language").click();
      await expect(page.locator("html")).toHaveAttribute("lang", lang);
    }
    await expect(page.getByRole("heading", { level: 1 })).not.toHaveText(otherHeading);
    expect(asked.map(language)).toEqual([first, other]);
    await context.setOffline(false);
    // Kept by the browser like the bundle's files: named after their content, for a year.
    const answer = await page.request.get(asked[1]);
    expect(answer.ok()).toBe(true);
    expect(answer.headers()["cache-control"]).toBe("public, max-age=31536000, immutable");
    expect(answer.headers()["content-type"]).toContain("application/json");
    expect((await answer.json()).length).toBeGreaterThan(900);
    await context.close();
  });
}

test("when the other language's texts cannot be fetched the page says so in its language, and a second try switches", async ({ page }) => {
  await page.route("**/texts/fr.*", (route) => route.abort());
  await open(page, "/", { folded: true });
  await page.getByRole("button", { name: "Passer en français" }).click();
  await expect(page.getByRole("alert").filter({ hasText: "The French texts could not be fetched" })).toBeVisible();
  await expect(page.locator("html")).toHaveAttribute("lang", "en");
  await expect(page.getByRole("heading", { level: 1 })).toHaveText("Control");
  await page.unroute("**/texts/fr.*");
  await page.getByRole("button", { name: "Passer en français" }).click();
  await expect(page.locator("html")).toHaveAttribute("lang", "fr");
  await expect(page.getByRole("heading", { level: 1 })).toHaveText("Pilotage");
  await expect(page.getByRole("alert").filter({ hasText: "could not be fetched" })).toHaveCount(0);
});
