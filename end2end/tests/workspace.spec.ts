// The workspace map: a top-view slice at the chosen height, coloured by the least tension or the
// conditioning, computed in the browser, with the platform on it.
import { expect, test } from "@playwright/test";
import { goHome, open, shot, watchErrors } from "./helpers";

test.beforeEach(async ({ request }) => {
  await goHome(request);
});

test("slices at chosen heights, coloured by tension or conditioning, with the platform", async ({ page }, info) => {
  const errors = watchErrors(page);
  await open(page, "/");
  const block = page.locator("#block-workspace");
  const map = block.locator("#workspace-map");
  await expect(map.locator("rect.cell")).toHaveCount(30 * 30);
  await expect(block.locator("#workspace-z-value")).toHaveText("1.00 m");
  await expect(map.locator("#workspace-platform")).toHaveCount(1);
  const reachable = async () => Number(await map.getAttribute("data-reachable"));
  const atHome = await reachable();
  expect(atHome).toBeGreaterThan(100);
  expect(atHome).toBeLessThan(900);
  await expect(block.locator("#workspace-legend")).toHaveAttribute("data-measure", "tension");
  await expect(block.locator("#workspace-legend")).toContainText(/\d\.\d\d N/);
  await block.scrollIntoViewIfNeeded();
  await block.screenshot({ path: shot(info.project.name, "workspace-tension") });

  // Another height, another area (the cells are recomputed in the browser).
  await block.locator("#workspace-z").fill("1.8");
  await expect(block.locator("#workspace-z-value")).toHaveText("1.80 m");
  await expect.poll(reachable).not.toBe(atHome);

  await block.locator("#workspace-measure").getByText("Conditioning").click();
  await expect(block.locator("#workspace-legend")).toHaveAttribute("data-measure", "conditioning");
  await expect(block.locator("#workspace-legend")).toContainText("σ_min");
  await block.screenshot({ path: shot(info.project.name, "workspace-conditioning") });

  await block.locator("#workspace-at-platform").click();
  await expect(block.locator("#workspace-z-value")).toHaveText("1.00 m");
  await expect.poll(reachable).toBe(atHome);
  expect(errors).toEqual([]);
});
