// What the live view costs: process CPU time of hammer-live, and of the
// page in headless Chromium, while four bodies stream at 30 Hz each (the
// shipped recording's rows four times, bodies 0-3 side by side, paced by
// hammer-live --rate 1), in one run of this script:
//
//   plain     hammer-live without --foxglove; Chromium showing about:blank
//   idle      hammer-live --foxglove, nobody watching; Chromium on about:blank
//   floor     hammer-live without --foxglove; Chromium showing a page of one
//             canvas of the plot's size (420 x 300) on which one line is
//             drawn five times a second, the page's drawing rate: what this
//             browser costs to show any canvas that changes at that rate
//   watched   hammer-live --foxglove, watched by the page in Chromium and
//             by a Foxglove client (@foxglove/ws-protocol) subscribed to
//             every channel
//
// Each figure is CPU seconds (user + system, /proc/PID/stat) over the same
// SECONDS of wall time of streaming, as a percentage of one core; Chromium's
// is that of all its processes. The server's cost is hammer-live's watched
// minus plain; the page's, Chromium's watched minus plain (what a browser
// costs showing nothing is not the page's). The live view's cost is their
// sum; the target ≤ 10 % of one core (docs/live.md, "Watching live"). The
// floor's Chromium minus plain is the part of the page's cost that no page
// drawing at that rate can avoid in this browser.
//
// usage: node watch_cpu.js HAMMER_LIVE RECORDING [SECONDS] [CHROMIUM]
// (NODE_PATH: the node_modules of tests/watch/package.json)
"use strict";

const { spawn, execFileSync } = require("node:child_process");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");
const WebSocket = require("ws");
const { FoxgloveClient } = require("@foxglove/ws-protocol");

const [hammerLive, recording, secondsText = "20", chromium = "chromium"] = process.argv.slice(2);
const SECONDS = Number(secondsText);
const BODIES = 4;
const TICK = Number(execFileSync("getconf", ["CLK_TCK"]).toString());

// Four bodies, 0.8 m apart, for SECONDS of the recording (then it is cut).
const lines = fs.readFileSync(recording, "utf8").split("\n").filter((l) => l && !l.startsWith("#"));
const xColumns = lines[0].split(",").map((n, i) => (n.endsWith("_x") ? i : -1)).filter((i) => i >= 0);
let stream = "body," + lines[0] + "\n";
let rows = 0;
for (const line of lines.slice(1)) {
  const cells = line.split(",");
  if (Number(cells[0]) > SECONDS + 2) break;
  for (let b = 0; b < BODIES; ++b) {
    const shifted = cells.map((c, i) => (xColumns.includes(i) && c !== "" ? (Number(c) + 0.8 * b).toFixed(6) : c));
    stream += b + "," + shifted.join(",") + "\n";
    ++rows;
  }
}

// CPU seconds of a process (and, with @p tree, of all its descendants).
function cpu(pid, tree = false) {
  const pids = [pid];
  if (tree) {
    for (const entry of fs.readdirSync("/proc")) {
      if (/^\d+$/.test(entry) && Number(entry) !== pid && descends(Number(entry), pid)) pids.push(Number(entry));
    }
  }
  let total = 0;
  for (const p of pids) {
    try {
      const stat = fs.readFileSync("/proc/" + p + "/stat", "utf8");
      const fields = stat.slice(stat.lastIndexOf(")") + 2).split(" ");
      total += (Number(fields[11]) + Number(fields[12])) / TICK;  // utime, stime
    } catch (e) {
      // gone meanwhile
    }
  }
  return total;
}

function descends(pid, ancestor) {
  for (let p = pid, depth = 0; p > 1 && depth < 20; ++depth) {
    if (p === ancestor) return true;
    try {
      const stat = fs.readFileSync("/proc/" + p + "/stat", "utf8");
      p = Number(stat.slice(stat.lastIndexOf(")") + 2).split(" ")[1]);
    } catch (e) {
      return false;
    }
  }
  return false;
}

// One opaque canvas, one short line drawn on it in an animation frame five times a second.
const FLOOR_PAGE = "data:text/html," + encodeURIComponent("<!DOCTYPE html><canvas width=420 height=300></canvas><script>" +
  "const c = document.querySelector('canvas'), g = c.getContext('2d', {alpha: false}); let n = 0;" +
  "g.fillStyle = '#fbfcfd'; g.fillRect(0, 0, 420, 300);" +
  "setInterval(() => requestAnimationFrame(() => { g.fillStyle = '#fbfcfd'; g.fillRect(0, 0, 420, 300);" +
  " g.strokeStyle = '#1f77b4'; g.beginPath(); g.moveTo(0, n % 300); g.lineTo(420, 300 - n++ % 300); g.stroke(); })), 200);" +
  "</script>");

const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

function printed(child, pattern) {
  return new Promise((resolve, reject) => {
    let out = "";
    const look = (d) => {
      out += d;
      const m = pattern.exec(out);
      if (m) resolve(m[1]);
    };
    child.stdout.on("data", look);
    child.stderr.on("data", look);
    child.on("exit", () => reject(new Error("exited:\n" + out)));
  });
}

async function openPage(url) {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), "hammer-watch-cpu-"));
  const browser = spawn(chromium, ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
    "--disable-dev-shm-usage", "--remote-debugging-address=127.0.0.1", "--remote-debugging-port=0",
    "--disable-background-networking", "--disable-component-update", "--disable-extensions", "--mute-audio",
    "--user-data-dir=" + profile, "--window-size=1280,1000", url],
  { stdio: ["ignore", "pipe", "pipe"] });
  await printed(browser, /DevTools listening on (ws:\/\/\S+)/);
  return { browser, profile };
}

function watchWithFoxglove(address) {
  const client = new FoxgloveClient({ ws: new WebSocket("ws://" + address, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  let messages = 0;
  client.on("advertise", (channels) => channels.forEach((c) => client.subscribe(c.id)));
  client.on("message", () => ++messages);
  return { client, count: () => messages };
}

async function run(kind) {
  const args = ["-", "--rate", "1", "--quiet"];
  if (kind !== "plain") args.push("--foxglove", "127.0.0.1:0");
  const live = spawn(hammerLive, args, { stdio: ["pipe", "pipe", "pipe"] });
  live.stdin.on("error", () => {});
  let page = null;
  let foxglove = null;
  if (kind === "watched") {
    const address = await printed(live, /live view on ws:\/\/([0-9.]+:[0-9]+)/);
    page = await openPage("http://" + address + "/");
    foxglove = watchWithFoxglove(address);
  } else {
    page = await openPage(kind === "floor" ? FLOOR_PAGE : "about:blank");
  }
  await sleep(3000);  // the browser started, the page loaded and subscribed
  // Written at once; hammer-live paces it. The first second is warm-up.
  live.stdin.write(stream);
  await sleep(1000);
  const start = { live: cpu(live.pid), page: cpu(page.browser.pid, true), wall: Date.now() };
  await sleep(SECONDS * 1000);
  const end = { live: cpu(live.pid), page: cpu(page.browser.pid, true), wall: Date.now() };
  const wall = (end.wall - start.wall) / 1000;
  const result = {
    kind,
    live: (100 * (end.live - start.live)) / wall,
    page: (100 * (end.page - start.page)) / wall,
    messages: foxglove ? foxglove.count() : 0,
  };
  if (foxglove) foxglove.client.close();
  page.browser.kill("SIGTERM");
  await new Promise((resolve) => page.browser.on("exit", resolve));
  // Chromium's helpers may still be writing there as it exits: what stays is a temporary folder.
  try {
    fs.rmSync(page.profile, { recursive: true, force: true, maxRetries: 5, retryDelay: 200 });
  } catch (e) {
    console.error("left " + page.profile + ": " + e.code);
  }
  live.kill("SIGTERM");
  await new Promise((resolve) => live.on("exit", resolve));
  return result;
}

async function main() {
  console.log("watch_cpu: " + BODIES + " bodies x 30 Hz (" + (BODIES * 30) + " frames/s), " + SECONDS +
    " s measured per run, " + rows + " rows written");
  const results = {};
  for (const kind of ["plain", "idle", "floor", "watched"]) {
    results[kind] = await run(kind);
    const r = results[kind];
    console.log("  " + kind.padEnd(8) + " hammer-live " + r.live.toFixed(2) + " % of a core, Chromium " +
      r.page.toFixed(2) + " %" + (kind === "watched" ? ", the Foxglove client got " + r.messages + " messages" : ""));
  }
  const server = results.watched.live - results.plain.live;
  const page = results.watched.page - results.plain.page;
  const total = server + page;
  console.log("live view: server " + server.toFixed(2) + " % + page " + page.toFixed(2) + " % = " +
    total.toFixed(2) + " % of a core (target <= 10 %): " + (total <= 10 ? "PASS" : "FAIL") +
    "; a canvas at the page's rate costs this browser " + (results.floor.page - results.plain.page).toFixed(2) + " %");
  process.exit(total <= 10 ? 0 : 1);
}

main().catch((error) => {
  console.error(error);
  process.exit(2);
});
