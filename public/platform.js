// The platform phone (/platform): after the Start tap, streams devicemotion (with the latest deviceorientation)
// to the robot over /api/platform/ws, keeps the screen awake, reconnects by itself, and shows what it sends.
// The sentences come from the page (data-text elements rendered by the app in its language), so this file holds
// no words. Message shapes: docs/PLATFORM_PHONE.md, "Samples" and "The WebSocket".
(() => {
  "use strict";
  const page = document.getElementById("platform");
  if (!page) return;
  const $ = (id) => document.getElementById(id);

  /** A few samples per message: at 60 Hz a message every 50 ms at most, so a knock reaches the robot fast. */
  const BATCH = 3;
  const FLUSH_MS = 50;
  /** Kept while the socket is away: about a second; older samples would only be refused as a flood. */
  const MAX_QUEUE = 60;
  /** An open socket that answers nothing for this long is taken for dead (Wi-Fi gone without a close). */
  const SILENT_SOCKET_MS = 3000;
  const FIRST_RETRY_MS = 1000;
  const LAST_RETRY_MS = 5000;
  /** Refused (another phone, not designated): the teacher may change that, so ask again now and then. */
  const REFUSED_RETRY_MS = 5000;
  /** No reading this long after Start: this device gives none. */
  const NO_SENSOR_MS = 3000;

  // The sentence `key` of the page, with each {name} replaced by values[name].
  const say = (key, values = {}) => {
    const element = page.querySelector(`[data-text="${key}"]`);
    let sentence = element ? element.textContent : key;
    for (const [name, value] of Object.entries(values)) sentence = sentence.split(`{${name}}`).join(String(value));
    return sentence;
  };

  let wanted = false; // Start was pressed and not Stop
  let socket = null;
  let welcomed = false;
  let maxBatch = 100;
  let retryTimer = null;
  let retryDelay = FIRST_RETRY_MS;
  let retryAt = 0;
  let queue = [];
  let flushTimer = null;
  let orientation = null;
  let sentTimes = []; // when each recent sample left, for the rate
  let lastHeard = 0;
  let awaitingAnswer = false;
  let gotReading = false;
  let counts = null;
  let lastRefusal = null; // [key, values]
  let state = ["state_idle", {}];
  let note = null; // key of a sentence about this device
  let wake = null; // "wake_on" | "wake_off"
  let wakeLock = null;

  const finite = (value) => typeof value === "number" && Number.isFinite(value);
  // A vector of the event as the sample's JSON has it, or null when the browser gave no value for it.
  const vector = (v, names) => {
    if (!v) return null;
    const out = {};
    for (const name of names) {
      if (!finite(v[name])) return null;
      out[name] = v[name];
    }
    return out;
  };
  const XYZ = ["x", "y", "z"];
  const ANGLES = ["alpha", "beta", "gamma"];

  function render() {
    const [key, values] = state;
    const shown = { ...values };
    if ("seconds" in shown) shown.seconds = Math.max(0, Math.ceil((retryAt - Date.now()) / 1000));
    if (shown.said) shown.reason = saidText(shown.said, shown.reason);
    $("platform-state").textContent = say(key, shown);
    page.dataset.state = key.replace("state_", "");
    const now = performance.now();
    sentTimes = sentTimes.filter((t) => now - t < 1000);
    $("platform-rate").textContent = say("rate", { rate: sentTimes.length });
    $("platform-accepted").textContent = counts ? String(counts.accepted) : "0";
    const refused = counts
      ? counts.non_finite + counts.out_of_range + counts.not_after_previous + counts.flood + counts.malformed
      : 0;
    $("platform-refused").textContent = String(refused);
    $("platform-last-refusal").textContent = lastRefusal ? say(lastRefusal[0], lastRefusal[1]) : say("none");
    $("platform-screen").textContent = wake ? say(wake) : "";
    $("platform-note").textContent = note ? say(note) : "";
    $("platform-start").hidden = wanted;
    $("platform-stop").hidden = !wanted;
  }

  // The said of a `refused` message in the page's language; the server's English reason for a code the page
  // has no sentence for.
  function saidText(said, reason) {
    const known = page.querySelector(`[data-text="${said.code}"]`);
    return known ? say(said.code, said) : reason;
  }

  function setState(key, values = {}) {
    state = [key, values];
    render();
  }

  function onMotion(event) {
    const withGravity = vector(event.accelerationIncludingGravity, XYZ);
    // A device without an accelerometer fires empty events: nothing to send.
    if (!withGravity) return;
    if (!gotReading) {
      gotReading = true;
      if (note === "no_sensor") note = null;
      if (welcomed) setState("state_streaming");
    }
    queue.push({
      t_ms: event.timeStamp,
      acceleration: vector(event.acceleration, XYZ),
      acceleration_including_gravity: withGravity,
      rotation_rate: vector(event.rotationRate, ANGLES),
      orientation,
    });
    if (queue.length > MAX_QUEUE) queue.splice(0, queue.length - MAX_QUEUE);
    if (queue.length >= BATCH) flush();
    else if (flushTimer === null) flushTimer = setTimeout(flush, FLUSH_MS);
  }

  function onOrientation(event) {
    const angles = vector(event, ANGLES);
    // Without a compass alpha is null: then no orientation rather than a refused sample.
    orientation = angles;
  }

  function flush() {
    clearTimeout(flushTimer);
    flushTimer = null;
    if (!socket || !welcomed || socket.readyState !== WebSocket.OPEN || queue.length === 0) return;
    // A slow network: let the socket's buffer drain first (the samples wait in the queue).
    if (socket.bufferedAmount > 32 * 1024) {
      flushTimer = setTimeout(flush, FLUSH_MS);
      return;
    }
    const batch = queue.splice(0, maxBatch);
    socket.send(JSON.stringify(batch));
    if (!awaitingAnswer) lastHeard = Date.now();
    awaitingAnswer = true;
    const now = performance.now();
    for (let i = 0; i < batch.length; i++) sentTimes.push(now);
    if (queue.length > 0) flushTimer = setTimeout(flush, 0);
  }

  function connect() {
    clearTimeout(retryTimer);
    retryTimer = null;
    const scheme = location.protocol === "https:" ? "wss:" : "ws:";
    let ws;
    try {
      ws = new WebSocket(`${scheme}//${location.host}/api/platform/ws`);
    } catch (error) {
      return retry(null);
    }
    socket = ws;
    welcomed = false;
    awaitingAnswer = false;
    let refused = null;
    setState("state_connecting");
    ws.onmessage = (event) => {
      if (socket !== ws) return;
      let message;
      try {
        message = JSON.parse(event.data);
      } catch (error) {
        return;
      }
      lastHeard = Date.now();
      awaitingAnswer = false;
      switch (message.kind) {
        case "welcome":
          welcomed = true;
          retryDelay = FIRST_RETRY_MS;
          maxBatch = message.max_batch || maxBatch;
          setState(gotReading ? "state_streaming" : "state_waiting");
          flush();
          break;
        case "ack":
          counts = message.counts;
          if (message.refused.length > 0) lastRefusal = [message.refused[0].code, message.refused[0]];
          render();
          break;
        case "malformed":
          counts = message.counts;
          lastRefusal = ["malformed", { reason: message.reason }];
          render();
          break;
        case "refused":
          refused = message;
          break;
      }
    };
    ws.onclose = () => {
      if (socket !== ws) return;
      socket = null;
      welcomed = false;
      if (wanted) retry(refused);
    };
  }

  function retry(refused) {
    if (refused && refused.said && refused.said.code === "platform_replaced") {
      // This device connected again (another tab): that one streams now, and this one must not take it back.
      stop(["state_ended", { said: refused.said, reason: refused.reason }]);
      return;
    }
    const delay = refused ? REFUSED_RETRY_MS : retryDelay;
    retryDelay = Math.min(retryDelay * 2, LAST_RETRY_MS);
    retryAt = Date.now() + delay;
    retryTimer = setTimeout(connect, delay);
    if (refused) setState("state_refused", { said: refused.said, reason: refused.reason, seconds: 0 });
    else setState("state_retry", { seconds: 0 });
  }

  async function keepAwake() {
    if (!wanted || !("wakeLock" in navigator)) {
      wake = wanted ? "wake_off" : wake;
      return render();
    }
    try {
      wakeLock = await navigator.wakeLock.request("screen");
      wake = "wake_on";
      // The browser lets go of it when the page is hidden; `visibilitychange` takes it again.
      wakeLock.addEventListener("release", () => {
        wakeLock = null;
      });
    } catch (error) {
      wake = "wake_off";
    }
    render();
  }

  async function start() {
    if (wanted) return;
    note = null;
    setState("state_permission");
    // iOS asks for the motion sensors only from inside a tap, and only through these calls.
    try {
      if (typeof DeviceMotionEvent !== "undefined" && typeof DeviceMotionEvent.requestPermission === "function") {
        if ((await DeviceMotionEvent.requestPermission()) !== "granted") throw new Error("denied");
      }
      if (
        typeof DeviceOrientationEvent !== "undefined" &&
        typeof DeviceOrientationEvent.requestPermission === "function"
      ) {
        // Orientation is optional: the samples go without it.
        await DeviceOrientationEvent.requestPermission().catch(() => "denied");
      }
    } catch (error) {
      note = "permission_denied";
      return setState("state_idle");
    }
    wanted = true;
    gotReading = false;
    window.addEventListener("devicemotion", onMotion);
    window.addEventListener("deviceorientation", onOrientation);
    setTimeout(() => {
      if (wanted && !gotReading) {
        note = "no_sensor";
        render();
      }
    }, NO_SENSOR_MS);
    keepAwake();
    connect();
  }

  function stop(why = ["state_stopped", {}]) {
    wanted = false;
    window.removeEventListener("devicemotion", onMotion);
    window.removeEventListener("deviceorientation", onOrientation);
    clearTimeout(retryTimer);
    clearTimeout(flushTimer);
    flushTimer = null;
    queue = [];
    const old = socket;
    socket = null;
    welcomed = false;
    if (old) old.close(1000);
    if (wakeLock) wakeLock.release().catch(() => {});
    wakeLock = null;
    wake = null;
    setState(why[0], why[1]);
  }

  // Once a second: the rate and the countdown move on, a dead socket is replaced.
  setInterval(() => {
    if (socket && welcomed && awaitingAnswer && Date.now() - lastHeard > SILENT_SOCKET_MS) {
      const dead = socket;
      socket = null;
      dead.close();
      connect();
    }
    render();
  }, 1000);

  // Not a secure context (http:// from another device): no motion sensors here. Point at this page on the
  // robot's HTTPS address (the one with this page's host if there is one) and unfold the certificate's warning.
  function showSecureAddress() {
    $("platform-insecure").hidden = false;
    $("platform-certificate").open = true;
    fetch("/api/addresses", { headers: { Accept: "application/json" } })
      .then((answer) => (answer.ok ? answer.json() : Promise.reject(answer.status)))
      .then((addresses) => {
        const secure = addresses.https_urls || [];
        const here = secure.find((url) => new URL(url).hostname === location.hostname) || secure[0];
        if (!here) {
          $("platform-no-secure").hidden = false;
          return;
        }
        const link = $("platform-secure-link");
        link.href = `${here}/platform`;
        link.textContent = `${here}/platform`;
        $("platform-secure").hidden = false;
      })
      .catch(() => {});
  }

  document.addEventListener("visibilitychange", () => {
    if (wanted && document.visibilityState === "visible" && !wakeLock) keepAwake();
  });
  $("platform-start").addEventListener("click", () => start());
  $("platform-stop").addEventListener("click", () => stop());
  if (!window.isSecureContext) showSecureAddress();
  render();
})();
