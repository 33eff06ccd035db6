// Setup: how far to trust a trilateration — residual per distance, how far a tape error moves each coil, the
// coplanar-coils warning and the mirror convention — all computed in the browser; and the Calibration page
// offers the same tape measurements as priors.
import { expect, test } from "@playwright/test";
import { open, shot, watchErrors } from "./helpers";

// The classroom square, measured with a little tape error: 3 m sides, diagonals √18, coils about 2 m high.
const distances = { ab: "3.002", ac: "4.241", ad: "2.999", bc: "3.001", bd: "4.244", cd: "2.998" };
const heights = { a: "2.001", b: "1.999", c: "2.002", d: "2.000" };

test("the report gives residuals, sensitivities, the coplanarity warning and the convention", async ({ page }, info) => {
  const errors = watchErrors(page);
  await open(page, "/setup");
  for (const [pair, value] of Object.entries(distances)) await page.locator(`#tri-${pair}`).fill(value);
  // Distances alone: flat coils, so the page warns that the heights cannot be told apart.
  await page.locator("#tri-solve").click();
  await expect(page.locator("#tri-coplanarity")).toHaveClass(/warn/);
  await expect(page.locator("#tri-coplanarity")).toContainText("cannot tell their heights apart");
  await expect(page.locator("#tri-convention")).toContainText("counter-clockwise seen from above");
  await expect(page.locator("#tri-sensitivity")).toHaveCount(0);
  await expect(page.locator("#tri-save")).toHaveCount(0);

  for (const [coil, value] of Object.entries(heights)) await page.locator(`#tri-h${coil}`).fill(value);
  await page.locator("#tri-solve").click();
  // Six distances, five unknowns: a real residual for each distance.
  await expect(page.locator("#tri-residuals")).toContainText(/AB -?\d+\.\d mm · AC/);
  const lines = page.locator("#tri-sensitivity li");
  await expect(lines).toHaveCount(4);
  await expect(lines.nth(0)).toContainText("Coil A defines the frame");
  await expect(lines.nth(1)).toContainText(/±5 mm on AB moves coil B by up to \d+\.\d mm/);
  await expect(lines.nth(2)).toContainText(/moves coil C by up to/);
  // With heights the flatness is explained, not a warning.
  await expect(page.locator("#tri-coplanarity")).not.toHaveClass(/warn/);
  await expect(page.locator("#tri-coplanarity")).toContainText("That is why the heights are measured");
  // A different tape error scales the sentence.
  await page.locator("#tri-tape-error").fill("2");
  await page.locator("#tri-solve").click();
  await expect(lines.nth(1)).toContainText("±2 mm on AB");
  await page.locator("#tri-tape-error").fill("0");
  await page.locator("#tri-solve").click();
  await expect(page.locator("#tri-error")).toContainText("tape error");
  await page.locator("#tri-tape-error").fill("5");
  await page.locator("#tri-solve").click();
  await page.locator("#block-trilateration").screenshot({ path: shot(info.project.name, "trilateration-report") });

  // The Calibration page offers the same measurements as its priors.
  await open(page, "/calibration");
  await expect(page.locator("#selfcal-priors-from-setup")).toBeVisible();
  await expect(page.locator("#prior-ac")).toHaveValue("4.241");
  await expect(page.locator("#prior-hc")).toHaveValue("2.002");
  expect(errors).toEqual([]);
});
