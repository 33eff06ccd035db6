// Programs written as steps — what sequences were — from the Control page: write one without typing a word of
// the language (with a field the page refuses, by name), reorder, save to the server's configuration, run it
// from the one list with live progress, pause and resume, abort; the emergency stop and a refused step preempt
// it and the page says why, naming the step. The same program is text too: "edit as text" shows it, and a
// program that says more than steps stays text.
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
  await page.locator(`#program-list li.program[data-name="${name}"]`).getByRole("button", { name: "Run" }).click();
  await expect(page.locator("#program-run-state")).toHaveAttribute("data-state", state, { timeout: 5_000 });
}

type Listed = { name: string; source: string };

async function saved(page: Page): Promise<Listed[]> {
  return (await page.request.get("/api/programs")).json();
}

test("write, save, run with progress, pause, resume and abort a program of steps", async ({ page }, info) => {
  const errors = watchErrors(page);
  await open(page, "/");
  const block = page.locator("#block-programs");
  const name = `tour-${info.project.name}`;
  const steps = block.locator("#program-steps > li.step");
  const topAdd = block.locator("#program-steps-view > .add-step");

  await block.locator("#program-new").click();
  await expect(block.locator("#program-view")).toHaveAttribute("data-view", "steps");
  await block.locator("#program-name").fill(name);
  await addStep(topAdd, "move_by");
  await steps.nth(0).locator('input[name="x"]').fill("0.1");
  await addStep(topAdd, "wait");
  await steps.nth(1).locator('input[name="seconds"]').fill("soon");
  await block.locator("#program-save").click();
  // Refused by the page, naming the field, and nothing is saved.
  await expect(block.locator("#program-steps-error")).toContainText("steps[1].seconds");
  await expect(block.locator("#program-steps-error")).toContainText("not a number");
  await expect(steps.nth(1).locator('input[name="seconds"]')).toHaveAttribute("aria-invalid", "true");
  await expect(steps.nth(1)).toHaveClass(/invalid/);
  expect((await saved(page)).map((p) => p.name)).not.toContain(name);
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
  // An absolute point far below the floor: the server refuses the program's line, the page names the step.
  await steps.nth(3).locator('input[name="x"]').fill("1.5");
  await steps.nth(3).locator('input[name="y"]').fill("1.5");
  await steps.nth(3).locator('input[name="z"]').fill("-3");
  await block.locator("#program-save").click();
  await expect(block.locator("#program-steps-error")).toContainText("steps[3].target");
  await expect(block.locator("#program-steps-error")).toContainText("below the floor");
  await expect(steps.nth(3).locator('input[name="z"]')).toHaveAttribute("aria-invalid", "true");
  await block.locator("#program-steps-view").screenshot({ path: shot(info.project.name, "steps-editor-error") });
  await steps.nth(3).locator("button.remove").click();
  await expect(steps).toHaveCount(3);

  await block.locator("#program-save").click();
  await expect(block.locator("#program-steps-error")).toHaveCount(0);
  const row = block.locator(`#program-list li.program[data-name="${name}"]`);
  await expect(row).toBeVisible();
  await expect(row).toHaveAttribute("data-kind", "steps");
  await expect(row).toContainText("6 steps");
  // Kept as the program's text, one step a line.
  const stored = (await saved(page)).find((p) => p.name === name)!;
  expect(stored.source).toBe(
    "move by (0.1, 0, 0)\nwait 1 s\nrepeat 2 {\n  move by (0, 0.05, 0)\n  move by (0, -0.05, 0)\n}\n",
  );

  // Run from the list: the progress follows live, pause and resume, then abort.
  await runAndWaitFor(page, name, "running");
  const run = block.locator("#program-run-state");
  await expect(run).toContainText(`"${name}" · step 1 of 3`);
  await expect(page.locator(".moving")).toContainText(`program "${name}"`);
  await expect(run).toContainText("step 2 of 3", { timeout: 10_000 });
  await block.locator("#program-pause").click();
  await expect(run).toHaveAttribute("data-state", "paused");
  await expect(run).toContainText("paused");
  await block.locator("#program-pause").click();
  await expect(run).toHaveAttribute("data-state", "running");
  await expect(run).toContainText("in the repeat, step 1 of 2", { timeout: 10_000 });
  await run.scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "steps-running"), fullPage: false });
  await block.locator("#program-abort").click();
  await expect(run).toHaveAttribute("data-state", "ended");
  await expect(run).toHaveAttribute("data-cause", "aborted");
  await expect(block.locator("#program-ended")).toHaveText("Aborted");
  await waitUntilIdle(page.request);

  // The emergency stop preempts it and says so.
  await runAndWaitFor(page, name, "running");
  await page.locator("#estop").click();
  await expect(run).toHaveAttribute("data-cause", "emergency_stop");
  await expect(block.locator("#program-ended")).toHaveText("Stopped by the emergency stop");
  await run.scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "steps-preempted"), fullPage: false });

  // Edit loads it back as steps; "edit as text" shows the same program as its text, untouched.
  await block.locator("#program-new").click();
  await expect(steps).toHaveCount(0);
  await row.getByRole("button", { name: "Edit" }).click();
  await expect(block.locator("#program-name")).toHaveValue(name);
  await expect(block.locator("#program-view")).toHaveAttribute("data-view", "steps");
  await expect(steps).toHaveCount(3);
  await block.locator("#program-as-text").click();
  await expect(block.locator("#program-view")).toHaveAttribute("data-view", "text");
  await expect(block.locator("#program-source")).toHaveValue(stored.source);
  // Said as steps can: back to steps. Said more (an emit): it stays text.
  await block.locator("#program-source").fill(`${stored.source}emit done\n`);
  await expect(block.locator("#program-as-steps")).toBeDisabled();
  await block.locator("#program-source").fill(stored.source);
  await block.locator("#program-as-steps").click();
  await expect(steps).toHaveCount(3);
  await row.getByRole("button", { name: "Delete" }).click();
  await expect(row).toHaveCount(0);
  // The browser logs the server's refusal of the unreachable target (400); nothing else may go wrong.
  expect(errors.filter((e) => !e.includes("status of 400"))).toEqual([]);
});

test("a step the workspace check refuses stops the run, naming the step and the rule", async ({ page }, info) => {
  await open(page, "/");
  const block = page.locator("#block-programs");
  const name = `down-${info.project.name}`;
  // Saved as the step editor writes it; the check at the save cannot see where the shift ends.
  const answer = await page.request.post("/api/programs/save", {
    data: { name, source: "wait 0.2 s\nmove by (0, 0, -5)\n" },
  });
  expect(answer.ok(), await answer.text()).toBeTruthy();
  await open(page, "/");
  await expect(block.locator(`#program-list li.program[data-name="${name}"]`)).toHaveAttribute("data-kind", "steps");
  await runAndWaitFor(page, name, "ended");
  await expect(block.locator("#program-run-state")).toHaveAttribute("data-cause", "workspace");
  const ended = block.locator("#program-ended");
  await expect(ended).toContainText("refused by the workspace check");
  await expect(ended).toContainText("step 2 (move by (+0.000, +0.000, -5.000))");
  await expect(ended).toContainText("below the floor");
  await block.locator(`#program-list li.program[data-name="${name}"]`).getByRole("button", { name: "Delete" }).click();
});

test("the one list and both views, in French: steps for a program of steps, text for any other", async ({ browser }, info) => {
  const context = await browser.newContext({ locale: "fr-FR", viewport: info.project.use.viewport });
  const page = await context.newPage();
  const errors = watchErrors(page);
  const steps = `étapes-${info.project.name}`;
  const text = `texte-${info.project.name}`;
  for (const [name, source] of [
    [steps, "aller à (1.4, 1.5, 1)\nrépéter 2 {\n  déplacer de (0.05, 0, 0)\n  attendre 0.5 s\n}\n"],
    [text, "interrompre {\n  boucle { déplacer de (0.05, 0, 0) }\n} quand bouton rouge\n"],
  ]) {
    const answer = await page.request.post("/api/programs/save", { data: { name, source } });
    expect(answer.ok(), await answer.text()).toBeTruthy();
  }
  await open(page, "/");
  const block = page.locator("#block-programs");
  await expect(block.locator(`li.program[data-name="${steps}"]`)).toContainText("5 étapes en tout");
  await expect(block.locator(`li.program[data-name="${text}"]`)).toHaveAttribute("data-kind", "text");
  await block.locator(`li.program[data-name="${steps}"]`).getByRole("button", { name: "Modifier" }).click();
  await expect(block.locator("#program-view")).toHaveText("Étapes");
  await expect(block.locator("#program-steps > li.step")).toHaveCount(2);
  await expect(block.locator("#program-steps > li.step").nth(1).locator(':scope > .step-fields input[name="times"]')).toHaveValue("2");
  await expect(block.locator("#program-as-text")).toHaveText("Modifier en texte");
  await block.locator("#program-editor").scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "steps-view-fr") });
  // A step changed on the phone: the text follows, in the program's own (French) keywords.
  await block.locator("#program-steps > li.step").nth(1).locator(':scope > .step-fields input[name="times"]').fill("3");
  await block.locator("#program-as-text").click();
  await expect(block.locator("#program-source")).toHaveValue(/^aller à \(1\.4, 1\.5, 1\)\nrépéter 3 \{/);
  await block.locator(`li.program[data-name="${text}"]`).getByRole("button", { name: "Modifier" }).click();
  await expect(block.locator("#program-view")).toHaveText("Texte");
  await expect(block.locator("#program-as-steps")).toBeDisabled();
  await expect(block.locator("#program-source")).toHaveValue(/quand bouton rouge/);
  await block.locator("#program-editor").scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "text-view-fr") });
  await block.locator("#program-list").scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "program-list-fr") });
  for (const name of [steps, text]) await page.request.post("/api/programs/delete", { data: { name } });
  expect(errors).toEqual([]);
  await context.close();
});

test("the same views in English at the phone's size", async ({ page, request }, info) => {
  const name = `square-${info.project.name}`;
  const answer = await request.post("/api/programs/save", {
    data: { name, source: "# Round the desk\nmove to (1.2, 1.2, 1)\nrepeat 2 {\n  move by (0.3, 0, 0)\n  wait 1 s\n}\n" },
  });
  expect(answer.ok(), await answer.text()).toBeTruthy();
  await open(page, "/");
  const block = page.locator("#block-programs");
  await block.locator(`li.program[data-name="${name}"]`).getByRole("button", { name: "Edit" }).click();
  await expect(block.locator("#program-view")).toHaveText("Steps");
  // The comment above the steps is kept, shown as a note.
  await expect(block.locator("#program-step-notes")).toHaveText("# Round the desk");
  await block.locator("#program-editor").scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "steps-view-en") });
  await block.locator("#program-list").scrollIntoViewIfNeeded();
  await page.screenshot({ path: shot(info.project.name, "program-list-en") });
  await request.post("/api/programs/delete", { data: { name } });
});
