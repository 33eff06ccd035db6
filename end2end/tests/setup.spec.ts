// Setup: trilateration from tape measurements, solved in the browser, saved on the server.
import { expect, test } from "@playwright/test";
import { open, shot, waitUntilIdle } from "./helpers";

// The default classroom square: 3 m sides, diagonals √18 = 4.243 m, every coil 2 m high.
const square = { ab: "3", ac: "4.243", ad: "3", bc: "3", bd: "4.243", cd: "3" };

async function typeDistances(page: import("@playwright/test").Page, d: Record<string, string>) {
  for (const [pair, value] of Object.entries(d)) await page.locator(`#tri-${pair}`).fill(value);
}

test("trilateration solves the tape measurements and saves the coordinates", async ({ page, request }, info) => {
  await waitUntilIdle(request);
  await open(page, "/setup");
  await typeDistances(page, square);
  for (const coil of ["a", "b", "c", "d"]) await page.locator(`#tri-h${coil}`).fill("2");
  await page.locator("#tri-solve").click();
  const coils = page.locator("#tri-coils tbody tr");
  await expect(coils).toHaveCount(4);
  // A at the origin, B along x at 3 m, C at (3, 3), all 2 m high.
  await expect(coils.nth(1)).toContainText("3.000");
  await expect(coils.nth(2).locator("td").nth(1)).toHaveText(/^(2\.99\d|3\.00\d)$/);
  await expect(page.locator("#tri-result .residuals")).toContainText("rms");
  await page.screenshot({ path: shot(info.project.name, "setup-trilateration"), fullPage: true });

  await page.locator("#tri-save").click();
  await expect(page.locator(".notice.done")).toBeVisible();
  const robot = await (await request.get("/api/robot")).json();
  expect(robot.robot.coils[1][0]).toBeCloseTo(3.0, 2);
  expect(robot.robot.coils[2][2]).toBeCloseTo(2.0, 3);
  // The coordinates block shows the saved values.
  await expect(page.locator("#coil-C-y")).toHaveValue(/^(2\.99\d|3\.00\d)$/);
});

test("an inconsistent set of distances is rejected with a named error", async ({ page }) => {
  await open(page, "/setup");
  // B and C 3 m from A, but 9 m apart: no triangle has these sides.
  await typeDistances(page, { ...square, bc: "9" });
  await page.locator("#tri-solve").click();
  await expect(page.locator("#tri-error")).toBeVisible();
  await expect(page.locator("#tri-error")).toContainText(/triangle|inconsistent|BC/i);
  await expect(page.locator("#tri-save")).toHaveCount(0);
});

test("a coordinate that is not a number is named before anything is saved", async ({ page }) => {
  await open(page, "/setup");
  await page.locator("#coil-B-z").fill("two");
  await expect(page.locator("#coordinates-check")).toContainText("B.z is not a number");
  await expect(page.locator("#coordinates-save")).toBeDisabled();
});
