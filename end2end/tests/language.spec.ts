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
