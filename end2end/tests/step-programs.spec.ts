// Sequences from the UI: write one (with a field the page refuses, by name), reorder, save to the server's
// configuration, run it with live progress, pause and resume, abort; the emergency stop and a refused step
// preempt it and the page says why.
import { expect, test, type Locator, type Page } from "@playwright/test";
import { goHome, open, shot, waitUntilIdle, watchErrors } from "./helpers";

test.beforeEach(async ({ request }) => {
  await goHome(request);
});

/** Adds a step of `kind` at the end of the list that `addRow` (an `.add-step`) belongs to. */
async function addStep(addRow: Locator, kind: string) {
  await addRow.locator("select").selectOption(kind);
  await addRow.locator("button").click();
}

async function runAndWaitFor(page: Page, name: string, state: string) {
  await page.locator(`li.sequence[data-name="${name}"]`).getByRole("button", { name: "Run" }).click();
  await expect(page.locator("#sequence-run")).toHaveAttribute("data-state", state, { timeout: 5_000 });
}

test("write, save, run with progress, pause, resume and abort a sequence", async ({ page, request }, info) => {
  const errors = watchErrors(page);
  await open(page, "/");
  const block = page.locator("#block-sequences");
  const name = `tour-${info.project.name}`;
  const steps = block.locator("#sequence-steps > li.step");
  const topAdd = block.locator("#sequence-editor > .add-step");

  await block.locator("#sequence-name").fill(name);
  await addStep(topAdd, "move_by");
  await steps.nth(0).locator('input[name="x"]').fill("0.1");
  await addStep(topAdd, "wait");
  await steps.nth(1).locator('input[name="seconds"]').fill("soon");
  await block.locator("#sequence-save").click();
  // Refused by the page, naming the field the way the server would, and nothing is saved.
  await expect(block.locator("#sequence-error")).toContainText("steps[1].seconds");
  await expect(block.locator("#sequence-error")).toContainText("not a number");
  await expect(steps.nth(1).locator('input[name="seconds"]')).toHaveAttribute("aria-invalid", "true");
  await expect(steps.nth(1)).toHaveClass(/invalid/);
  const none = await (await request.get("/api/sequences")).json();
  expect(none.map((s: { name: string }) => s.name)).not.toContain(name);
  await steps.nth(1).locator('input[name="seconds"]').fill("1");

  // A repeat block with two shifts inside.
  await addStep(topAdd, "repeat");
  const repeat = steps.nth(2);
  await repeat.locator('input[name="times"]').fill("2");
  const innerAdd = repeat.locator(".repeat-body > .add-step");
  await expect(innerAdd.locator('option[value="repeat"]'), "no repeat inside a repeat").toHaveCount(0);
  await addStep(innerAdd, "move_by");
  await addStep(innerAdd, "move_by");
  const inner = repeat.locator("ol.inner > li.step");
  await inner.nth(0).locator('input[name="y"]').fill("0.05");
  await inner.nth(1).locator('input[name="y"]').fill("-0.05");

  // Reorder: the wait goes up, then back down; an extra step is added and removed.
  await steps.nth(1).locator("button.up").click();
  await expect(steps.nth(0)).toHaveAttribute("data-kind", "wait");
  await steps.nth(0).locator("button.down").click();
  await expect(steps.nth(0)).toHaveAttribute("data-kind", "move_by");
  await addStep(topAdd, "go_to");
  await expect(steps).toHaveCount(4);
  // An absolute point far below the floor: the server refuses it, naming the step's target.
  await steps.nth(3).locator('input[name="x"]').fill("1.5");
  await steps.nth(3).locator('input[name="y"]').fill("1.5");
  await steps.nth(3).locator('input[name="z"]').fill("-3");
  await block.locator("#sequence-save").click();
  await expect(block.locator("#sequence-error")).toContainText("steps[3].target");
  await expect(steps.nth(3).locator('input[name="z"]')).toHaveAttribute("aria-invalid", "true");
  await block.locator("#sequence-editor").screenshot({ path: shot(info.project.name, "sequence-editor-error") });
  await steps.nth(3).locator("button.remove").click();
  await expect(steps).toHaveCount(3);

  await block.locator("#sequence-save").click();
  await expect(block.locator("#sequence-error")).toHaveCount(0);
  const row = block.locator(`li.sequence[data-name="${name}"]`);
  await expect(row).toBeVisible();
  await expect(row).toContainText("6 steps");
  const stored = (await (await request.get("/api/sequences")).json()).find((s: { name: string }) => s.name === name);
  expect(stored.steps).toEqual([
    { kind: "move_by", delta: [0.1, 0, 0] },
    { kind: "wait", seconds: 1 },
    {
      kind: "repeat",
      times: 2,
      steps: [
        { kind: "move_by", delta: [0, 0.05, 0] },
        { kind: "move_by", delta: [0, -0.05, 0] },
      ],
    },
  ]);

  // Run: the progress follows live, pause and resume, then abort.
  await runAndWaitFor(page, name, "running");
  const run = block.locator("#sequence-run");
  await expect(run).toContainText(`"${name}": step 1 of 3`);
  await expect(page.locator(".moving")).toContainText(`sequence "${name}"`);
  await expect(run).toContainText("step 2 of 3", { timeout: 10_000 });
  await block.locator("#sequence-pause").click();
  await expect(run).toHaveAttribute("data-state", "paused");
  await expect(run).toContainText("paused");
  await block.locator("#sequence-pause").click();
  await expect(run).toHaveAttribute("data-state", "running");
  await expect(run).toContainText("repetition 1 of 2", { timeout: 10_000 });
  await run.scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "sequence-running"), fullPage: false });
  await block.locator("#sequence-abort").click();
  await expect(run).toHaveAttribute("data-state", "ended");
  await expect(run).toHaveAttribute("data-cause", "aborted");
  await expect(block.locator("#sequence-ended")).toContainText("Aborted — aborted during step 3");
  await waitUntilIdle(request);

  // The emergency stop preempts it and says so.
  await runAndWaitFor(page, name, "running");
  await page.locator("#estop").click();
  await expect(run).toHaveAttribute("data-cause", "emergency_stop");
  await expect(block.locator("#sequence-ended")).toHaveText("Stopped by the emergency stop");
  await run.scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "sequence-preempted"), fullPage: false });

  // Edit loads it back; Delete removes it from the configuration.
  await block.locator("#sequence-new").click();
  await expect(steps).toHaveCount(0);
  await row.getByRole("button", { name: "Edit" }).click();
  await expect(block.locator("#sequence-name")).toHaveValue(name);
  await expect(steps).toHaveCount(3);
  await row.getByRole("button", { name: "Delete" }).click();
  await expect(row).toHaveCount(0);
  // The browser logs the server's refusal of the unreachable target (422); nothing else may go wrong.
  expect(errors.filter((e) => !e.includes("status of 422"))).toEqual([]);
});

test("a step the workspace check refuses stops the run, naming the step and the rule", async ({ page }, info) => {
  await open(page, "/");
  const block = page.locator("#block-sequences");
  const name = `down-${info.project.name}`;
  await block.locator("#sequence-name").fill(name);
  const topAdd = block.locator("#sequence-editor > .add-step");
  await addStep(topAdd, "wait");
  const steps = block.locator("#sequence-steps > li.step");
  await steps.nth(0).locator('input[name="seconds"]').fill("0.2");
  await addStep(topAdd, "move_by");
  await steps.nth(1).locator('input[name="z"]').fill("-5");
  await block.locator("#sequence-save").click();
  await expect(block.locator(`li.sequence[data-name="${name}"]`)).toBeVisible();
  await runAndWaitFor(page, name, "ended");
  await expect(block.locator("#sequence-run")).toHaveAttribute("data-cause", "workspace");
  await expect(block.locator("#sequence-ended")).toContainText("refused by the workspace check");
  await expect(block.locator("#sequence-ended")).toContainText("step 2");
  await expect(block.locator("#sequence-ended")).toContainText("below the floor");
  await block.locator(`li.sequence[data-name="${name}"]`).getByRole("button", { name: "Delete" }).click();
});
