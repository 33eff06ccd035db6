// French all the way through: every error the API documents (docs/API.md, Errors), and what the server pushes
// (a motion stopped, a coil fault, a program's end, a lost heartbeat), provoked from the French page, comes out
// in French — the server sends codes with their numbers, the page words them.
import { expect, test, type Browser, type Locator, type Page } from "@playwright/test";
import { PIN_URL, TEACHER_PIN, goHome, open, shot, waitUntilIdle } from "./helpers";

/** Words of English sentences that no French one of the page uses. */
const ENGLISH =
  /\b(the|is|are|not|and|only|may|must|this|that|with|from|press|wait|running|first|cannot|would|of|to|be|no|coil|motor|busy|refused|stopped|failed|lost|detected|zeroed|until|moving)\b/i;

/** `locator` shows `french` and no English word. */
async function expectFrench(locator: Locator, french: string | RegExp) {
  await expect(locator).toContainText(french);
  const text = await locator.innerText();
  expect(text.match(ENGLISH), `English in the French page: "${text}"`).toBeNull();
}

async function openFrench(page: Page, path: string, baseURL: string) {
  await page.context().addCookies([{ name: "i18n_pref_locale", value: "fr", url: baseURL }]);
  await open(page, path);
  await expect(page.locator("html")).toHaveAttribute("lang", "fr");
}

/** A JSON POST as the page sends it. */
async function post(page: Page, path: string, body: unknown) {
  const answer = await page.request.post(path, { data: body, headers: { "Content-Type": "application/json" } });
  expect(answer.ok(), `${path}: ${await answer.text()}`).toBeTruthy();
}

test.describe("on the demo server", () => {
  test.beforeEach(async ({ request }) => {
    await goHome(request);
  });

  test.afterEach(async ({ request }) => {
    await waitUntilIdle(request);
    const reset = await request.post("/api/sim/reset", { data: {}, headers: { "Content-Type": "application/json" } });
    expect(reset.ok(), await reset.text()).toBeTruthy();
  });

  test("busy, what is moving, and the emergency stop", async ({ page, baseURL }, info) => {
    await openFrench(page, "/", baseURL!);
    await page.locator("#goto-z").fill("0,5");
    await page.locator("#goto-go").click();
    await expectFrench(page.locator(".moving .what"), "En mouvement : aller à (1.500, 1.500, 0.500)");
    await page.locator("#jog-plus-x").click();
    await expectFrench(page.locator(".notice.busy"), "Occupé : aller à (1.500, 1.500, 0.500) est en cours");
    await post(page, "/api/stop", {});
    await expectFrench(page.locator(".notice.stopped"), "Arrêté : arrêt d'urgence");
    await page.screenshot({ path: shot(info.project.name, "french-stopped"), fullPage: false });
  });

  test("coil faults: not detected, zero lost, a failed command, a fault during a move", async ({ page, baseURL }) => {
    await openFrench(page, "/", baseURL!);
    await post(page, "/api/sim/fault", { coil: "A", fault: "detach" });
    await expectFrench(page.locator("#block-status tr.coil-message").first(), "moteur non détecté");
    await page.locator("#jog-plus-x").click();
    await expectFrench(page.locator(".notice.refused"), "Refusé (A) : la bobine A n'est pas prête : moteur non détecté");

    await post(page, "/api/sim/fault", { coil: "A", fault: "attach" });
    await expectFrench(page.locator("#block-status tr.coil-message").first(), "zéro perdu");
    await page.locator("#jog-plus-x").click();
    await expectFrench(page.locator(".notice.refused"), "la bobine A n'est pas à zéro");
    await post(page, "/api/sim/reset", {});

    // A command the drive refuses: 503 drive, in the simulator's message (typed in French here).
    await post(page, "/api/sim/fault", { coil: "B", fault: "fail_next", message: "câble coincé" });
    await page.locator('#block-coils li[data-coil="B"] button.wind').click();
    await expectFrench(page.locator(".notice.failed"), "bobine B : la communication a échoué : câble coincé");

    // A coil unplugged during a move ends it, naming the coil.
    await page.locator("#goto-z").fill("0,5");
    await page.locator("#goto-go").click();
    await expect(page.locator(".moving")).toBeVisible();
    await post(page, "/api/sim/fault", { coil: "C", fault: "detach" });
    await expectFrench(page.locator(".notice.stopped"), "Arrêté : bobine C : moteur non détecté");
  });

  test("a STOP that a coil's drive does not take names that coil and says to cut the power", async ({ page, baseURL }, info) => {
    await openFrench(page, "/", baseURL!);
    // During a move: the motion's own end (motion_stopped) must not cover the words about D.
    await post(page, "/api/move", { target: [1.2, 1.3, 0.8] });
    await expect(page.locator(".motion-bar .moving")).toBeVisible();
    // D's link answers 3 s late: the server waits 250 ms for every drive to take the stop, then answers.
    const slowFor = 3000;
    await post(page, "/api/sim/fault", { coil: "D", fault: "slow", delay_ms: slowFor });
    const pressed = Date.now();
    await page.locator("#estop").click();
    await expectFrench(
      page.locator(".notice.failed"),
      "L'arrêt n'a pas atteint toutes les bobines (bobine D : la communication a échoué : le variateur n'a pas pris " +
        "l'arrêt en 250 ms ; l'ordre est encore en route). Si le robot bouge encore, coupez son alimentation.",
    );
    await page.screenshot({ path: shot(info.project.name, "french-stop-failed"), fullPage: false });
    // The move has ended (its motion_stopped came before or after the stop's answer) and did not cover them.
    await expect(page.locator(".motion-bar .moving")).toHaveCount(0, { timeout: 10_000 });
    await expect(page.locator(".notice.failed")).toContainText("L'arrêt n'a pas atteint toutes les bobines");
    // The stop still on its way to D lands once its 3 s have passed; nothing shows it, so wait them out before
    // the next test moves the robot.
    await post(page, "/api/sim/fault", { coil: "D", fault: "slow", delay_ms: 0 });
    await page.waitForTimeout(Math.max(0, pressed + slowFor + 200 - Date.now()));
  });

  test("a target out of reach, coils that cannot hold a platform, a fit without data", async ({ page, baseURL }) => {
    await openFrench(page, "/", baseURL!);
    // A program's step below the floor, refused by the server when saved, said at the step.
    const block = page.locator("#block-programs");
    await block.locator("#program-new").click();
    await block.locator("#program-name").fill(`fr-${test.info().project.name}`);
    const add = block.locator("#program-steps-view > .add-step");
    await add.locator("select").selectOption("go_to");
    await add.locator("button").click();
    const step = block.locator("#program-steps > li.step").first();
    await step.locator('input[name="x"]').fill("1,5");
    await step.locator('input[name="y"]').fill("1,5");
    await step.locator('input[name="z"]').fill("-3");
    await block.locator("#program-save").click();
    await expectFrench(block.locator("#program-steps-error"), "la cible est à -3.000 m de haut, sous le sol");

    // 400 invalid: two coils 5 mm apart, refused by the page or by the server, in French either way.
    await openFrench(page, "/setup", baseURL!);
    await page.locator("#coil-D-x").fill("3");
    await page.locator("#coil-D-y").fill("3");
    await page.locator("#coil-D-z").fill("2,005");
    const save = page.locator("#coordinates-save");
    if (await save.isEnabled()) {
      await save.click();
      await expectFrench(page.locator(".notice.refused"), "la bobine D est à moins de 1 cm de la bobine C");
    } else {
      await expectFrench(page.locator("#coordinates-check"), /bobine|coordonn/);
    }

    // 422 invalid: a calibration fit with one pose.
    await openFrench(page, "/calibration", baseURL!);
    await page.locator("#selfcal-clear").click();
    await page.locator("#selfcal-count").fill("12");
    await page.locator("#selfcal-propose").click();
    await page.locator("#selfcal-pose-list li[data-home=true] button.record-home").click();
    await expect(page.locator("#selfcal-recorded")).toContainText("1 poses");
    await page.locator("#selfcal-fit-button").click();
    await expectFrench(page.locator("#selfcal-refused .server-reason"), "l'étalonnage demande au moins");
    await page.locator("#selfcal-clear").click();
  });

  test("a program of steps' end and its current step", async ({ page, baseURL }) => {
    const name = `fr-end-${test.info().project.name}`;
    await post(page, "/api/programs/save", { name, source: "attendre 1 s\ndéplacer de (0, 0, -5)\n" });
    await openFrench(page, "/", baseURL!);
    await page.locator(`#program-list li.program[data-name="${name}"] button.run`).click();
    await expectFrench(page.locator("#program-run-state"), "attendre 1 s");
    await expectFrench(page.locator("#program-ended"), "étape 2 (décaler de (+0.000, +0.000, -5.000))");
    await expectFrench(page.locator("#program-ended"), "refusée par le contrôle de l'espace de travail");
    await expectFrench(page.locator(".notice.stopped"), "Arrêté : ligne 2");
    await post(page, "/api/programs/delete", { name });
  });

  test("Setup shows what half a turn of the drum is, and edits the radius", async ({ page, baseURL, request }) => {
    await openFrench(page, "/setup", baseURL!);
    const block = page.locator("#block-drum");
    // The seed's drum by default.
    await expectFrench(block.locator("#drum-half-turn"), "½ tour = 3.50 cm");
    await block.locator("#drum-radius").fill("20");
    await expectFrench(block.locator("#drum-half-turn-typed"), "avec 20.00 mm : ½ tour = 6.28 cm");
    await block.locator("#drum-radius").fill("2000");
    await block.locator("#drum-save").click();
    await expectFrench(block.locator(".form-error"), "pas un nombre de millimètres");
    await block.locator("#drum-radius").fill("20");
    await block.locator("#drum-save").click();
    await expectFrench(page.locator(".notice.done"), "½ tour = 6.28 cm");
    await expectFrench(block.locator("#drum-half-turn"), "½ tour = 6.28 cm");
    const robot = await (await request.get("/api/robot")).json();
    expect(robot.robot.winches.map((w: { drum_radius_m: number }) => w.drum_radius_m)).toEqual([0.02, 0.02, 0.02, 0.02]);
    // In English too; then the seed's drum again.
    await page.getByRole("button", { name: "Switch to English" }).click();
    await expect(block.locator("#drum-half-turn")).toHaveText("½ turn = 6.28 cm");
    await post(page, "/api/robot/drum", { drum_radius_m: 0.035 / Math.PI });
  });

  test("the robot out of reach, an answer not understood, an error from between", async ({ page, baseURL }) => {
    await openFrench(page, "/", baseURL!);
    const jog = page.locator("#jog-plus-x");
    // The Wi-Fi lost: the request never gets an answer. The browser's own English stays in the console.
    await page.route("**/api/jog", (route) => route.abort("internetdisconnected"));
    await jog.click();
    await expectFrench(page.locator(".notice.failed"), "Échec : le robot n'a pas répondu");
    await page.unroute("**/api/jog");
    // A page older or newer than the server: an answer that is not what it expects.
    await page.route("**/api/jog", (route) => route.fulfill({ status: 200, contentType: "application/json", body: "[1, 2" }));
    await jog.click();
    await expectFrench(page.locator(".notice.failed"), "la réponse du robot n'a pas été comprise");
    await page.unroute("**/api/jog");
    // A proxy or a captive portal answering in the robot's place.
    await page.route("**/api/jog", (route) => route.fulfill({ status: 502, contentType: "text/html", body: "<h1>Bad Gateway</h1>" }));
    await jog.click();
    await expectFrench(page.locator(".notice.failed"), "l'erreur 502");
    await page.unroute("**/api/jog");
  });

  test("a hold-to-jog whose heartbeats stop", async ({ page, baseURL }) => {
    await openFrench(page, "/", baseURL!);
    await page.locator("#jog-hold").check();
    // The heartbeats never reach the server: it stops the motion after 0.5 s and says why.
    await page.route("**/api/jog/heartbeat", (route) => route.abort());
    const button = page.locator("#jog-plus-x");
    await button.scrollIntoViewIfNeeded();
    await button.hover();
    await page.mouse.down();
    await expectFrench(page.locator(".notice.stopped"), "signal de maintien perdu");
    await page.mouse.up();
  });
});

/** A device of the PIN server whose page believes it has `role` (its session answer is held back from it). */
async function deviceBelieving(browser: Browser, role: "driver" | "teacher"): Promise<Page> {
  const page = await (await browser.newContext({ baseURL: PIN_URL })).newPage();
  await page.route("**/api/session", (route) =>
    route.fulfill({
      json: { demo: false, role, may_drive: true, client: "c-stale", name: null, driver: null },
    }),
  );
  return page;
}

test.describe("on the server with a teacher PIN", () => {
  test.use({ baseURL: PIN_URL });

  test("a viewer's order and a driver's set-up are refused in French", async ({ browser }) => {
    // 403 viewer: the page thinks it drives (its session is stale), the server knows it is a viewer.
    const viewer = await deviceBelieving(browser, "driver");
    await openFrench(viewer, "/", PIN_URL);
    await expect(viewer.locator("#jog-plus-x")).toBeEnabled();
    await viewer.locator("#jog-plus-x").click();
    await expectFrench(viewer.locator(".notice.failed"), "cet appareil est spectateur");
    await viewer.context().close();

    // 403 teacher_only: a real driver whose page thinks it is the teacher saves the coil coordinates.
    const teacher = await (await browser.newContext({ baseURL: PIN_URL })).newPage();
    await post(teacher, "/api/session/unlock", { pin: TEACHER_PIN });
    const driver = await deviceBelieving(browser, "teacher");
    await openFrench(driver, "/setup", PIN_URL);
    const id = (await (await driver.request.get("/api/session")).json()).client;
    await expect
      .poll(async () => (await (await teacher.request.get("/api/session/clients")).json()).map((c: { id: string }) => c.id))
      .toContain(id);
    await post(teacher, "/api/session/hand", { client: id });
    await expect(driver.locator("#coordinates-save")).toBeEnabled();
    await driver.locator("#coordinates-save").click();
    await expectFrench(driver.locator(".notice.failed"), "seul l'enseignant peut faire cela (/api/robot/coils)");
    await post(teacher, "/api/session/take", {});
    await driver.context().close();
    await teacher.context().close();
  });
});
