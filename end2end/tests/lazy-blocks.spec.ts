// The blocks most visits do not open start folded, and their code (a WASM chunk of its own, `cargo leptos build
// --split`) is fetched the first time one is unfolded; a chunk that cannot be fetched says so, in the page's
// language, with a retry that works; a block whose activity runs unfolds itself.
import { expect, test, type Page } from "@playwright/test";
import { goHome, open, shot } from "./helpers";

/** A block's own chunk (`split_<module>.<hash>.wasm`) or one the blocks share (`chunk_<n>.<hash>.wasm`). */
const CHUNK = /\/pkg\/(split|chunk)_[^/]*\.wasm$/;

/** The chunks `page` fetches from now on, by path. */
function watchChunks(page: Page): string[] {
  const chunks: string[] = [];
  page.on("request", (request) => {
    const path = new URL(request.url()).pathname;
    if (CHUNK.test(path)) chunks.push(path);
  });
  return chunks;
}

test("the classroom's blocks start folded and fetch their code when first unfolded", async ({ page }, info) => {
  const chunks = watchChunks(page);
  await open(page, "/", { folded: true });
  for (const id of ["session", "join", "platform", "challenge", "programs", "workspace", "maths"]) {
    await expect(page.locator(`#block-${id} .block-title`)).toHaveAttribute("aria-expanded", "false");
    await expect(page.locator(`#block-${id}-body`)).toBeHidden();
  }
  // The seed's controls are there and live without any chunk.
  await expect(page.locator("#block-goto-body")).toBeVisible();
  expect(chunks, "no block's code before it is opened").toEqual([]);
  await page.screenshot({ path: shot(info.project.name, "control-folded"), fullPage: true });

  await page.locator("#block-maths .block-title").click();
  await expect(page.locator("#maths-lengths")).toBeVisible();
  expect(chunks.some((path) => path.includes("/split_control_maths.")), `the maths view's code: ${chunks}`).toBe(true);
  expect(chunks.some((path) => path.includes("/split_control_programs.")), "only the block opened").toBe(false);
  // Remembered: the next visit unfolds it again by itself.
  await page.reload();
  await expect(page.locator("main")).toHaveAttribute("data-hydrated", "true");
  await expect(page.locator("#maths-lengths")).toBeVisible();
  await expect(page.locator("#block-programs-body")).toBeHidden();
});

test("the platform phone's page is a chunk of its own: fetched before that page hydrates, never by Control", async ({ page }) => {
  const chunks = watchChunks(page);
  await open(page, "/", { folded: true });
  await page.locator("#block-join .block-title").click();
  await expect(page.locator("#join-list a")).toHaveCount(1);
  expect(chunks.some((path) => path.includes("/split_control_join.")), `who may join: ${chunks}`).toBe(true);
  expect(chunks.some((path) => path.includes("/split_page_platform.")), "Control fetched the platform page").toBe(false);
  await page.goto("/platform");
  await expect(page.locator("main")).toHaveAttribute("data-hydrated", "true");
  expect(chunks.some((path) => path.includes("/split_page_platform.")), `the platform page: ${chunks}`).toBe(true);
});

for (const { language, failed, retry } of [
  { language: "en", failed: "could not be fetched", retry: "Try again" },
  { language: "fr", failed: "n'a pas pu être chargé", retry: "Réessayer" },
]) {
  test(`a block whose code cannot be fetched says so and offers a retry that works (${language})`, async ({
    page,
    baseURL,
  }) => {
    if (language === "fr") {
      await page.context().addCookies([{ name: "i18n_pref_locale", value: "fr", url: baseURL }]);
    }
    let refuse = true;
    await page.route(CHUNK, (route) => (refuse ? route.abort() : route.continue()));
    await open(page, "/", { folded: true });
    await expect(page.locator("html")).toHaveAttribute("lang", language);
    await page.locator("#block-workspace .block-title").click();
    const missing = page.locator("#block-workspace .chunk-missing");
    await expect(missing).toBeVisible();
    await expect(missing).toContainText(failed);
    await expect(page.locator("#block-workspace .loading")).toHaveCount(0);
    // The rest of the page still works: the go-to preview answers.
    const length = page.locator('#goto-preview tr[data-cable="A"] .length');
    const before = await length.textContent();
    await page.locator("#goto-x").fill("1.2");
    await expect(length).not.toHaveText(before ?? "");
    refuse = false;
    await missing.getByRole("button", { name: retry }).click();
    await expect(page.locator("main")).toHaveAttribute("data-hydrated", "true");
    await expect(page.locator("#workspace-z")).toBeVisible();
    await expect(page.locator("#block-workspace .chunk-missing")).toHaveCount(0);
  });
}

test("a running program unfolds its block", async ({ page, request }) => {
  await goHome(request);
  const name = `unfold-${test.info().project.name}`;
  const saved = await request.post("/api/programs/save", { data: { name, source: "wait 3 s\n" } });
  expect(saved.ok(), await saved.text()).toBeTruthy();
  await open(page, "/", { folded: true });
  await expect(page.locator("#block-programs-body")).toBeHidden();
  const run = await request.post("/api/programs/run", { data: { name } });
  expect(run.ok(), await run.text()).toBeTruthy();
  await expect(page.locator("#block-programs-body")).toBeVisible();
  await expect(page.locator("#block-programs .program-run")).toBeVisible();
  await request.post("/api/programs/abort");
  await request.post("/api/programs/delete", { data: { name } });
});

test("the self-calibration steps start folded and fetch their code when first unfolded", async ({ page }) => {
  const chunks = watchChunks(page);
  await open(page, "/calibration", { folded: true });
  for (const id of ["selfcal-poses", "selfcal-priors", "selfcal-fit", "selfcal-apply"]) {
    await expect(page.locator(`#block-${id} .block-title`)).toHaveAttribute("aria-expanded", "false");
    await expect(page.locator(`#block-${id}-body`)).toBeHidden();
  }
  await expect(page.locator("#block-zero-body")).toBeVisible();
  expect(chunks.filter((path) => path.includes("/split_calibration_")), "no step's code yet").toEqual([]);
  await page.locator("#block-selfcal-poses .block-title").click();
  await expect(page.locator("#selfcal-count")).toBeVisible();
  expect(chunks.some((path) => path.includes("/split_calibration_poses.")), `${chunks}`).toBe(true);
});
