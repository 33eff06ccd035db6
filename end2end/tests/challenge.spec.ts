// The Pythagoras challenge from the UI: a round with the coil buttons only and one with the Cartesian
// controls, success detected by the server, a round ended without success; the table, the chart, the CSV.
import { expect, test, type APIRequestContext, type Page } from "@playwright/test";
import { goHome, open, shot, waitUntilIdle, watchErrors } from "./helpers";

/** Where one half-turn of coil A (winding) takes the platform from home, by the server's forward kinematics:
 * a target the coil buttons reach exactly. */
async function afterOneHalfTurnOfA(request: APIRequestContext): Promise<number[]> {
  await goHome(request);
  const state = await (await request.get("/api/state")).json();
  const robot = await (await request.get("/api/robot")).json();
  const lengths = [...state.lengths];
  lengths[0] -= Math.PI * robot.robot.winches[0].drum_radius_m;
  const answer = await request.post("/api/kinematics/fk", { data: { lengths } });
  expect(answer.ok(), await answer.text()).toBeTruthy();
  return (await answer.json()).position;
}

async function startRound(page: Page, target: number[], mode: "coils" | "cartesian", student: string) {
  const setup = page.locator("#challenge-setup");
  // The segmented choices hide their radio buttons: a person taps the label.
  await setup.locator("label").filter({ has: page.locator('input[name="challenge-source"][value="point"]') }).click();
  for (const [i, axis] of ["x", "y", "z"].entries()) {
    await setup.locator(`#challenge-${axis}`).fill(target[i].toFixed(3));
  }
  await setup.locator("#challenge-radius").fill("2");
  await setup.locator("#challenge-student").fill(student);
  await setup.locator("#challenge-mode label").filter({ has: page.locator(`input[value="${mode}"]`) }).click();
  await expect(setup.locator(`#challenge-mode input[value="${mode}"]`)).toBeChecked();
  await setup.locator("#challenge-start").click();
  await expect(page.locator("#challenge-live")).toBeVisible();
}

test("a round in each mode, success detected; the table, the chart and the CSV show them", async ({ page, request }, info) => {
  const errors = watchErrors(page);
  const target = await afterOneHalfTurnOfA(request);
  const before = (await (await request.get("/api/challenge/results")).json()).length;
  await open(page, "/");
  const block = page.locator("#block-challenge");

  // A tap on the picture's top view fills x and y (the middle of the view is about the middle of the robot).
  const top = page.locator("#block-picture svg.robot-view.top");
  await top.scrollIntoViewIfNeeded();
  await top.click();
  await expect
    .poll(async () => Math.abs(Number(await page.locator("#challenge-x").inputValue()) - 1.5))
    .toBeLessThan(0.3);
  await block.scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "challenge-setup"), fullPage: false });

  // Round 1: coil buttons only.
  await startRound(page, target, "coils", "Ada");
  // The picture shows the target as the circle of its success radius, in both views, while the round runs.
  await expect(page.locator("#block-picture circle.goal")).toHaveCount(2);
  await expect(page.locator("#block-picture .legend .swatch.goal")).toBeVisible();
  await expect(page.locator("#block-jog .lock-note")).toContainText("coil buttons only");
  await expect(page.locator("#jog-plus-x")).toBeHidden();
  await expect(page.locator("#goto-go")).toBeHidden();
  await expect(block.locator(".challenge-about")).toHaveAttribute("data-mode", "coils");
  const distance = Number(((await block.locator("#challenge-distance").textContent()) ?? "").replace(" m", ""));
  expect(distance).toBeGreaterThan(0.02);
  const t0 = Number(((await block.locator("#challenge-timer").textContent()) ?? "").replace(" s", ""));
  await expect
    .poll(async () => Number(((await block.locator("#challenge-timer").textContent()) ?? "").replace(" s", "")))
    .toBeGreaterThan(t0);
  await block.scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "challenge-running"), fullPage: false });
  await page.locator('#block-coils li[data-coil="A"] button.wind').click();
  await expect(block.locator("#challenge-last")).toContainText("Ada: Success in", { timeout: 20_000 });
  await expect(block.locator("#challenge-last")).toHaveClass(/success/);
  await expect(page.locator("#block-picture circle.goal")).toHaveCount(0);
  await expect(page.locator("#jog-plus-x")).toBeVisible();

  // Round 2: Cartesian controls only, 10 cm along x from home (a straight move home after a coil step).
  await goHome(request);
  await startRound(page, [1.6, 1.5, 1.0], "cartesian", "Bo");
  await expect(page.locator("#block-coils .lock-note")).toContainText("Go to and Jog only");
  await expect(page.locator("#block-coils ul.coil-steps")).toBeHidden();
  await page.locator("#block-jog").getByText("10 cm").click();
  await page.locator("#jog-plus-x").click();
  await expect(block.locator("#challenge-last")).toContainText("Bo: Success in", { timeout: 20_000 });

  // Round 3: ended by the teacher before the target is reached — a failure.
  await goHome(request);
  await startRound(page, [1.5, 1.8, 1.0], "cartesian", "Cy");
  await block.locator("#challenge-stop").click();
  await expect(block.locator("#challenge-last")).toContainText("Cy: Round ended");

  const rows = block.locator("#challenge-results tbody tr");
  await expect(rows).toHaveCount(before + 3);
  await expect(rows.nth(before)).toHaveAttribute("data-mode", "coils");
  await expect(rows.nth(before)).toHaveAttribute("data-success", "true");
  await expect(rows.nth(before + 1)).toHaveAttribute("data-mode", "cartesian");
  await expect(rows.nth(before + 1)).toHaveAttribute("data-success", "true");
  await expect(rows.nth(before + 2)).toHaveAttribute("data-success", "false");
  await expect(rows.nth(before + 2)).toContainText("Cy");

  // The chart: per mode a success-rate bar and a median-time bar, each as tall as its value and labelled
  // with it, computed here from the server's results.
  const chart = block.locator("#challenge-chart");
  type Round = { mode: string; success: boolean; time_s: number };
  const results: Round[] = await (await request.get("/api/challenge/results")).json();
  const median = (values: number[]) => {
    const sorted = [...values].sort((a, b) => a - b);
    const mid = Math.floor(sorted.length / 2);
    return sorted.length % 2 ? sorted[mid] : (sorted[mid - 1] + sorted[mid]) / 2;
  };
  const figures = ["coils", "cartesian"].map((mode) => {
    const rounds = results.filter((r) => r.mode === mode);
    const times = rounds.filter((r) => r.success).map((r) => r.time_s);
    return { mode, rate: rounds.filter((r) => r.success).length / rounds.length, median: median(times) };
  });
  const slowest = Math.max(1, ...figures.map((f) => f.median));
  const bar = async (mode: string, index: number) => {
    const rect = chart.locator(`rect.bar-${mode}`).nth(index);
    return { height: Number(await rect.getAttribute("height")), title: (await rect.locator("title").textContent()) ?? "" };
  };
  // The tallest median bar is full height: the scale of every bar.
  const full = Math.max(...(await Promise.all(figures.map((f) => bar(f.mode, 1)))).map((b) => b.height));
  expect(full).toBeGreaterThan(0);
  for (const f of figures) {
    await expect(chart.locator(`rect.bar-${f.mode}`)).toHaveCount(2);
    const rate = await bar(f.mode, 0);
    expect(rate.title, `${f.mode} success rate`).toContain(`${(100 * f.rate).toFixed(0)} %`);
    expect(rate.height, `${f.mode} success-rate bar`).toBeCloseTo(full * f.rate, 0);
    const time = await bar(f.mode, 1);
    expect(time.title, `${f.mode} median`).toContain(`${f.median.toFixed(1)} s`);
    expect(time.height, `${f.mode} median bar`).toBeCloseTo((full * f.median) / slowest, 0);
  }
  await chart.scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "challenge-results"), fullPage: false });

  // The CSV link gives the same rounds.
  const href = await block.locator("#challenge-csv").getAttribute("href");
  const csv = await (await request.get(href!)).text();
  const lines = csv.trim().split("\n");
  expect(lines[0]).toBe("student,mode,time_s,success,judged_by_eye,distance_m,radius_m,target_x,target_y,target_z");
  expect(lines).toHaveLength(before + 4);
  expect(lines[before + 1]).toMatch(/^Ada,coils,[\d.]+,true,/);
  expect(lines[before + 2]).toMatch(/^Bo,cartesian,[\d.]+,true,/);
  expect(lines[before + 3]).toMatch(/^Cy,cartesian,[\d.]+,false,/);
  expect(errors).toEqual([]);
});

test("a target out of reach is refused before the start, naming the field", async ({ page, request }) => {
  await goHome(request);
  await open(page, "/");
  const setup = page.locator("#challenge-setup");
  await setup.locator("#challenge-z").fill("-1");
  await expect(setup.locator("#challenge-preview")).toContainText("cannot be reached");
  await setup.locator("#challenge-start").click();
  await expect(setup.locator("#challenge-error")).toContainText("target");
  await setup.locator("#challenge-z").fill("abc");
  await setup.locator("#challenge-start").click();
  await expect(setup.locator("#challenge-error")).toContainText("z is not a number");
  expect((await (await request.get("/api/state")).json()).challenge).toBeNull();
});

test("the teacher judges a real target by eye, sends the platform back to the start, and reads the class summary", async ({ page, request }, info) => {
  const errors = watchErrors(page);
  await goHome(request);
  const start = (await (await request.get("/api/state")).json()).position;
  const round = await request.post("/api/challenge/start", { data: { target: [1.8, 1.5, 1.0], radius_m: 0.01, mode: "cartesian", student: "Eve" } });
  expect(round.ok(), await round.text()).toBeTruthy();
  expect((await request.post("/api/move", { data: { target: [1.75, 1.5, 1.0] } })).ok()).toBeTruthy();
  // At rest where the student put it, 5 cm short of the target.
  await expect
    .poll(async () => {
      const state = await (await request.get("/api/state")).json();
      return state.motion === null ? Math.abs(state.position[0] - 1.75) : 1;
    }, { timeout: 20_000 })
    .toBeLessThan(0.001);
  await open(page, "/");
  const block = page.locator("#block-challenge");
  // Five centimetres off by the cable lengths, but the student's pointer touches the real target: success by eye.
  await block.locator("#challenge-success").click();
  await expect(block.locator("#challenge-last")).toContainText("Eve");
  const last = block.locator("#challenge-results tbody tr").last();
  await expect(last.locator(".success")).toHaveText("yes (by eye)");
  await expect(last.locator(".distance")).toHaveText(/^(4\.9|5\.0|5\.1)$/);
  // The summary says it in numbers: the Cartesian row counts the round, won within a minute.
  const cartesian = block.locator('#challenge-summary tr[data-mode="cartesian"]');
  await expect(cartesian.locator(".within")).not.toHaveText("–");
  await page.screenshot({ path: shot(info.project.name, "challenge-judged") });
  // Back to the start, under the lock: the platform returns where the round began.
  await block.locator("#challenge-back").click();
  await expect
    .poll(async () => {
      const state = await (await request.get("/api/state")).json();
      return state.motion === null ? Math.hypot(...state.position.map((v: number, i: number) => v - start[i])) : 1;
    }, { timeout: 20_000 })
    .toBeLessThan(0.002);
  expect(errors).toEqual([]);
});
