// The live page in a real browser: headless Chromium loads
// http://HOST:PORT/ from hammer-live --foxglove while the shipped recording
// is replayed through it at --rate 3 (two bodies: the recording's rows as
// body 0 and, one metre to its left, as body 1). Once the page is connected
// the stream is written into hammer-live's stdin; the test then reads, over
// the DevTools protocol, what the page has drawn into its DOM: a skeleton
// drawn on a body's canvas (its joints, and inked pixels), a plot with
// points (and its first line's pixels on the plot's canvas), a decision and a Macarena detection in the list of events. It
// teaches body 0 from the page (the teach button, "wave" typed into its
// prompt, then Done: the run's teacher must have taken both commands), and
// keeps a screenshot of the page live
// (WORK_DIR/watch_page.png, the CI artefact). hammer-live is then stopped
// by SIGTERM and must exit 0.
//
// usage: node page_in_browser.js HAMMER_LIVE RECORDING WORK_DIR [CHROMIUM]
"use strict";

const assert = require("node:assert/strict");
const { spawn } = require("node:child_process");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");
const WebSocket = require("ws");

const [hammerLive, recording, work, chromium = "chromium"] = process.argv.slice(2);
fs.mkdirSync(work, { recursive: true });
const screenshot = path.join(work, "watch_page.png");
const TIMEOUT_MS = 60000;

const lines = fs.readFileSync(recording, "utf8").split("\n").filter((l) => l && !l.startsWith("#"));
const xColumns = lines[0].split(",").map((n, i) => (n.endsWith("_x") ? i : -1)).filter((i) => i >= 0);
// The recording is played twice, the second time carried on in time (its
// times shifted by the recording's length and one frame), so that the
// stream is still running when the test teaches from the page, however
// long the page took to show what came before.
const timeColumn = lines[0].split(",").indexOf("time");
const times = lines.slice(1).map((l) => Number(l.split(",")[timeColumn]));
const length = times[times.length - 1] - times[0] + (times[1] - times[0]);
let stream = "body," + lines[0] + "\n";
for (const pass of [0, 1]) {
  for (const line of lines.slice(1)) {
    const cells = line.split(",").map((c, i) => (i === timeColumn ? (Number(c) + pass * length).toFixed(6) : c));
    const shifted = cells.map((c, i) => (xColumns.includes(i) && c !== "" ? (Number(c) - 1).toFixed(6) : c));
    stream += "0," + cells.join(",") + "\n1," + shifted.join(",") + "\n";
  }
}

const children = [];
function start(program, args, name) {
  const child = spawn(program, args, { stdio: ["pipe", "pipe", "pipe"] });
  child.output = "";
  child.stdout.on("data", (d) => (child.output += d));
  child.stderr.on("data", (d) => (child.output += d));
  child.exited = new Promise((resolve) => child.on("exit", (code, signal) => resolve({ code, signal })));
  child.name = name;
  children.push(child);
  return child;
}

// Resolves with the first match of @p pattern in what @p child prints.
function printed(child, pattern) {
  return new Promise((resolve, reject) => {
    const look = () => {
      const m = pattern.exec(child.output);
      if (m) resolve(m[1]);
    };
    child.stdout.on("data", look);
    child.stderr.on("data", look);
    child.on("exit", () => reject(new Error(child.name + " exited:\n" + child.output)));
    look();
  });
}

// A DevTools-protocol connection to one page target.
async function devtools(browserUrl, pageUrl) {
  const ws = new WebSocket(browserUrl);
  await new Promise((resolve, reject) => {
    ws.on("open", resolve);
    ws.on("error", reject);
  });
  let next = 1;
  const pending = new Map();
  const listeners = [];
  ws.on("message", (data) => {
    const m = JSON.parse(data);
    if (m.id && pending.has(m.id)) {
      const { resolve, reject } = pending.get(m.id);
      pending.delete(m.id);
      if (m.error) reject(new Error(JSON.stringify(m.error)));
      else resolve(m.result);
    } else if (m.method) {
      for (const l of listeners) l(m);
    }
  });
  const send = (method, params = {}, sessionId) =>
    new Promise((resolve, reject) => {
      const id = next++;
      pending.set(id, { resolve, reject });
      ws.send(JSON.stringify({ id, method, params, sessionId }));
    });
  const { targetId } = await send("Target.createTarget", { url: "about:blank" });
  const { sessionId } = await send("Target.attachToTarget", { targetId, flatten: true });
  const page = (method, params) => send(method, params, sessionId);
  await page("Page.enable");
  await page("Emulation.setDeviceMetricsOverride", { width: 1280, height: 1000, deviceScaleFactor: 1, mobile: false });
  // The teach button's prompt: answered with a gesture name.
  listeners.push((m) => {
    if (m.method === "Page.javascriptDialogOpening" && m.sessionId === sessionId)
      page("Page.handleJavaScriptDialog", { accept: true, promptText: "wave" });
  });
  await page("Page.navigate", { url: pageUrl });
  const evaluate = async (expression) => {
    const r = await page("Runtime.evaluate", { expression, returnByValue: true, awaitPromise: true });
    if (r.exceptionDetails) throw new Error(expression + ": " + JSON.stringify(r.exceptionDetails));
    return r.result.value;
  };
  return { ws, page, evaluate };
}

// Polls @p expression in the page until it is truthy (the page draws as frames come).
async function until(browser, expression, what) {
  const deadline = Date.now() + TIMEOUT_MS;
  for (;;) {
    const value = await browser.evaluate(expression).catch(() => undefined);
    if (value) return value;
    if (Date.now() > deadline) throw new Error("the page never showed " + what);
    await new Promise((resolve) => setTimeout(resolve, 100));
  }
}

async function main() {
  const live = start(hammerLive, ["-", "--rate", "3", "--foxglove", "127.0.0.1:0", "--quiet"], "hammer-live");
  const address = await printed(live, /live view on ws:\/\/([0-9.]+:[0-9]+)/);
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), "hammer-watch-chromium-"));
  const browser = start(chromium, ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
    "--disable-dev-shm-usage", "--remote-debugging-address=127.0.0.1", "--remote-debugging-port=0",
    "--user-data-dir=" + profile, "about:blank"], "chromium");
  const browserUrl = await printed(browser, /DevTools listening on (ws:\/\/\S+)/);
  const page = await devtools(browserUrl, "http://" + address + "/");

  await until(page, "document.body && document.body.dataset.state === 'live'", "its connection");
  // Stopped by SIGTERM before the stream is all written: the pipe breaks, as expected.
  live.stdin.on("error", () => {});
  live.stdin.end(stream);

  const drawn = await until(page,
    "(() => { const b = document.querySelector('article.body[data-body=\"0\"]');" +
    " return b && Number(b.dataset.drawn) > 0 && Number(b.dataset.points) > 0 ? " +
    " { joints: Number(b.dataset.drawn), points: Number(b.dataset.points) } : null; })()",
    "body 0 drawn with a plot");
  const decision = await until(page, "(() => { const e = document.querySelector('#events li.decision');" +
    " return e ? e.textContent : null; })()", "a decision in the events");
  // The first Macarena ends at 11 s of the recording: about 4 s in at --rate 3.
  const detection = await until(page, "(() => { const e = document.querySelector('#events li.detection');" +
    " return e ? e.textContent : null; })()", "a detection in the events");
  assert.match(detection, /macarena/);
  const bothBodies = await until(page,
    "document.querySelectorAll('article.body').length === 2 && " +
    "Number(document.querySelector('article.body[data-body=\"1\"]').dataset.drawn) > 0", "body 1 drawn");
  assert.ok(bothBodies);
  // The canvas really holds the drawing: pixels of body 0's colour on its skeleton canvas.
  // (The canvas is opaque: a pixel is inked when it is near that colour, #1f78b5.)
  const inked = await page.evaluate("(() => { const c = document.querySelector('article.body[data-body=\"0\"] " +
    "canvas.skeleton'); const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data; let n = 0;" +
    " for (let i = 0; i < d.length; i += 4) if (Math.abs(d[i] - 0x1f) + Math.abs(d[i + 1] - 0x78) +" +
    " Math.abs(d[i + 2] - 0xb5) < 30) ++n; return n; })()");
  assert.ok(inked > 200, "the skeleton canvas is drawn on (" + inked + " pixels)");
  // The plot's lines are on its canvas: pixels of the first pair's colour (#1f77b4).
  const plotted = await page.evaluate("(() => { const c = document.querySelector('article.body[data-body=\"0\"] " +
    "canvas.plot'); const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data; let n = 0;" +
    " for (let i = 0; i < d.length; i += 4) if (Math.abs(d[i] - 0x1f) + Math.abs(d[i + 1] - 0x77) +" +
    " Math.abs(d[i + 2] - 0xb4) < 30) ++n; return n; })()");
  assert.ok(plotted > 50, "the plot canvas has its first line (" + plotted + " pixels)");

  // Teaching body 0 from the page: the prompt is answered "wave"; the run's
  // teacher replies, and the page offers Done, which ends the demonstration.
  const body0 = "document.querySelector('article.body[data-body=\"0\"] ";
  await page.evaluate(body0 + ".teach-start').click()");
  const reply = await until(page, body0 + ".teach-reply').textContent", "the teach reply");
  assert.equal(await page.evaluate(body0 + ".teach-done').hidden"), false, "Done offered after: " + reply);
  // A demonstration needs frames: Done once the page has shown 6 more
  // (3 of body 0; the page shows what the server has already handled).
  const framesAtTeach = await page.evaluate("Number(document.body.dataset.frames)");
  await until(page, "Number(document.body.dataset.frames) >= " + (framesAtTeach + 6), "frames after teach");
  await page.evaluate(body0 + ".teach-done').click()");
  const doneReply = await until(page, "(() => { const r = " + body0 + ".teach-reply').textContent;" +
    " return r !== " + JSON.stringify(reply) + " ? r : null; })()", "the reply to done");

  const frames = await page.evaluate("Number(document.body.dataset.frames)");
  const events = await page.evaluate("Number(document.body.dataset.events)");
  const shot = await page.page("Page.captureScreenshot", { format: "png" });
  fs.writeFileSync(screenshot, Buffer.from(shot.data, "base64"));
  console.log("page: body 0 drawn with " + drawn.joints + " joints, its plot with " + drawn.points +
    " points; events '" + decision + "' and '" + detection + "'; " + frames + " frames and " + events + " events shown so far;" +
    " teach replies '" + reply + "', '" + doneReply + "'; screenshot " + screenshot);

  live.kill("SIGTERM");
  const end = await live.exited;
  assert.equal(end.code, 0, "hammer-live after SIGTERM:\n" + live.output);
  assert.match(live.output, /live view: 1 viewers/);
  assert.match(live.output, /control: ok: .*\[teach wave 0\]/, "the teacher got the page's command");
  assert.match(live.output, /control: ok: .*\[done\]/);
  page.ws.close();
  browser.kill("SIGTERM");
  await browser.exited;
  // Chromium's helpers may still be writing there as it exits: what stays is a temporary folder.
  try {
    fs.rmSync(profile, { recursive: true, force: true, maxRetries: 5, retryDelay: 200 });
  } catch (e) {
    console.error("left " + profile + ": " + e.code);
  }
}

main().catch((error) => {
  console.error(error);
  for (const c of children) {
    console.error("--- " + c.name + " printed:\n" + c.output.slice(-4000));
    c.kill("SIGKILL");
  }
  process.exit(1);
});
