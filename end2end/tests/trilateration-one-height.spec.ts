// Setup without measured heights: the six distances alone are solved and saved under the stated assumption that
// every coil is at one typed height; distances that contradict it show in the residuals.
import { expect, test } from "@playwright/test";
import { open, waitUntilIdle } from "./helpers";

// The default classroom square: 3 m sides, diagonals √18 = 4.243 m, every coil 2 m high.
const square = { ab: "3", ac: "4.243", ad: "3", bc: "3", bd: "4.243", cd: "3" };

test("six distances and one height for every coil are solved and saved", async ({ page, request }) => {
  await waitUntilIdle(request);
  await open(page, "/setup");
  for (const [pair, value] of Object.entries(square)) await page.locator(`#tri-${pair}`).fill(value);
  for (const coil of ["a", "b", "c", "d"]) await page.locator(`#tri-h${coil}`).fill("");
  // Distances alone: solved, but not saveable (the floor is unknown).
  await page.locator("#tri-one-height").fill("");
  await page.locator("#tri-solve").click();
  await expect(page.locator("#tri-coils tbody tr")).toHaveCount(4);
  await expect(page.locator("#tri-save")).toHaveCount(0);
  // With the assumption stated: saveable, and said so.
  await page.locator("#tri-one-height").fill("2");
  await page.locator("#tri-solve").click();
  await expect(page.locator("#tri-assumed")).toContainText("every coil at 2.000 m");
  await expect(page.locator("#tri-coils tbody tr").nth(2)).toContainText("2.000");
  await expect(page.locator("#tri-coplanarity")).toBeVisible();
  await page.locator("#tri-save").click();
  await expect(page.locator(".notice.done")).toBeVisible();
  const robot = await (await request.get("/api/robot")).json();
  expect(robot.robot.coils.map((c: number[]) => c[2])).toEqual([2, 2, 2, 2].map((z) => expect.closeTo(z, 6)));
  expect(robot.robot.coils[2][0]).toBeCloseTo(3.0, 2);
});
