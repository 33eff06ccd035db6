// French and English: the switch changes every label, is remembered, and a first visit follows the browser.
import { expect, test } from "@playwright/test";
import { open, shot } from "./helpers";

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

  for (const path of ["/setup", "/calibration"]) {
    await open(page, path);
    await expect(page.locator("html")).toHaveAttribute("lang", "fr");
    await page.screenshot({ path: shot(info.project.name, `${path.slice(1)}-fr`), fullPage: true });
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
