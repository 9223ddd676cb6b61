// HAMMER's live page: a Foxglove WebSocket client (foxglove.websocket.v1) of
// the server that serves this page. It subscribes to /hammer/view (every
// body as last seen, ten times a second) and /hammer/events, and shows, per
// body, the skeleton, the pairs' scores over the last seconds and a teach
// button (POST /control); beside them the last events.
//
// What it costs a browser is most of what the live view costs (docs/live.md,
// "What it costs"), so it draws as little as it can:
// - nothing happens between messages: a message marks what it changed, and
//   one animation frame, at most RENDER_HZ times a second, draws it all
//   (skeletons, plots, the event list, the data attributes), so that the
//   browser composites one frame per snapshot rather than one per message;
//   the event list is updated at most EVENTS_HZ times a second;
// - a body's panel scrolled out of sight is not drawn; it is drawn whole
//   again as it comes back into view;
// - a plot is drawn incrementally: its bitmap is scrolled left by the time
//   gone by and only the new column is drawn; the whole plot is redrawn
//   only when its scale, its pairs or its clock change;
// - the events that arrived since the list was last updated go into it in
//   one insertion, never one per message;
// - the canvases are opaque, their size in CSS pixels, no shadows or
//   transparency; the panels are layout-contained, so a change inside one
//   lays out and paints that panel alone.
//
// What it has drawn is also written into data attributes (the page's
// <body data-frames data-events data-state>, each body's <article
// data-body data-drawn data-points>), so that a test can read them.
"use strict";

(function () {
  const SUBPROTOCOL = "foxglove.websocket.v1";
  // The colours of watch.cpp's scene, by body id.
  const BODY_COLOURS = ["#1f78b5", "#d62629", "#2ba12b", "#9466bd", "#ff800d", "#17bfcf"];
  const PAIR_COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
    "#7f7f7f", "#bcbd22", "#17becf", "#393b79", "#637939", "#8c6d31", "#843c39", "#7b4173"];
  const BACKGROUND = "#fbfcfd";
  const PLOT_SECONDS = 10;
  // At most this many frames drawn a second. The server sends ten snapshots
  // a second (watch.hpp, kViewPeriod); five drawn frames move a skeleton
  // smoothly enough for a person following a gesture (a Macarena pose lasts
  // 0.5 s, a thrown ball about 1 s) and scroll a 10 s plot by 8 pixels at a
  // time; every snapshot still reaches the plots, which keep ten points a
  // second.
  const RENDER_HZ = 5;
  // The event list, text a person reads, at most twice a second: new lines
  // shift the whole list, so that each listing repaints all of it.
  const EVENTS_HZ = 2;
  const MAX_EVENTS = 40;

  const topics = new Map();         // subscription id -> topic
  const subscribedChannels = new Map();  // channel id -> subscription id
  const bodies = new Map();         // body id -> view
  const dirty = new Set();          // views changed since the last frame
  const panels = new Map();         // a body's <article> -> its view
  let newEvents = [];               // events since the last frame, oldest first
  let frames = 0;
  let events = 0;
  let nextSubscription = 1;
  let renderQueued = false;
  let lastRender = -1e9;
  let lastListed = -1e9;
  const decoder = new TextDecoder();

  function colourOf(body) {
    const n = BODY_COLOURS.length;
    return BODY_COLOURS[((body % n) + n) % n];
  }

  function setState(state, text) {
    document.body.dataset.state = state;
    const status = document.getElementById("status");
    status.textContent = text;
    status.className = "status " + state;
  }

  // ------------------------------------------------------------ a body's view

  function viewOf(body) {
    let view = bodies.get(body);
    if (view) return view;
    const node = document.getElementById("body-template").content.firstElementChild.cloneNode(true);
    node.dataset.body = String(body);
    node.querySelector(".title").textContent = "body " + body;
    node.querySelector(".swatch").style.background = colourOf(body);
    const skeleton = node.querySelector("canvas.skeleton");
    const plot = node.querySelector("canvas.plot");
    view = {
      body: body,
      node: node,
      skeleton: skeleton,
      skeletonContext: skeleton.getContext("2d", { alpha: false }),
      plot: plot,
      plotContext: plot.getContext("2d", { alpha: false }),
      legend: node.querySelector(".legend"),
      spheres: [],
      segments: [],
      series: new Map(),  // pair -> { colour, points: [[time, value], ...], drawn: time of its last point drawn }
      latest: 0,
      skeletonDirty: true,
      plotDirty: false,
      // What the plot's bitmap shows: its scale and the time at its right edge (null: nothing yet).
      scale: null,
      drawnTo: null,
      pointCount: 0,
      visible: true,  // until the observer says otherwise
    };
    panels.set(node, view);
    visibility.observe(node);
    wireTeaching(view);
    document.getElementById("nobody").hidden = true;
    // In the order of their ids.
    const list = document.getElementById("bodies");
    let before = null;
    for (const other of list.querySelectorAll("article.body")) {
      if (Number(other.dataset.body) > body) {
        before = other;
        break;
      }
    }
    list.insertBefore(node, before);
    bodies.set(body, view);
    changed(view);
    return view;
  }

  function setRetired(body, retired, why) {
    const view = bodies.get(body);
    if (!view) return;
    view.node.classList.toggle("retired", retired);
    view.node.querySelector(".retired-note").textContent = retired ? "(retired: " + why + ")" : "";
  }

  // ------------------------------------------------------------ the channels

  // Every body as last seen, ten times a second (/hammer/view).
  function onView(snapshot) {
    for (const b of snapshot.bodies) {
      const view = viewOf(b.body);
      view.spheres = b.joints.map((j) => ({ x: j[0], y: j[1], z: j[2] }));
      view.segments = [];
      for (let i = 0; i + 1 < b.bones.length; i += 2) view.segments.push(view.spheres[b.bones[i]], view.spheres[b.bones[i + 1]]);
      view.skeletonDirty = true;
      addScores(view, b.time, b.pairs);
      ++frames;
      changed(view);
    }
  }

  function addScores(view, t, pairs) {
    // A clock that went back (a new timeline) starts the plot afresh.
    if (t < view.latest) {
      for (const series of view.series.values()) series.points.length = 0;
      view.drawnTo = null;
    }
    view.latest = t;
    for (const name of Object.keys(pairs)) {
      let series = view.series.get(name);
      if (!series) {
        series = { colour: PAIR_COLOURS[view.series.size % PAIR_COLOURS.length], points: [], drawn: -Infinity };
        view.series.set(name, series);
        const item = document.createElement("li");
        const key = document.createElement("i");
        key.style.background = series.colour;
        item.appendChild(key);
        item.appendChild(document.createTextNode(name));
        view.legend.appendChild(item);
        view.drawnTo = null;  // a new line: the whole plot again
      }
      const value = pairs[name];
      if (value !== null) series.points.push([t, value]);
      let old = 0;
      while (old < series.points.length && series.points[old][0] < t - PLOT_SECONDS) ++old;
      if (old) series.points.splice(0, old);
    }
    view.plotDirty = true;
  }

  function onEvent(e) {
    ++events;
    if (e.kind === "entered") {
      viewOf(e.body);
      setRetired(e.body, false, "");
    } else if (e.kind === "retired") {
      setRetired(e.body, true, e.label);
      const view = bodies.get(e.body);
      if (view) {
        view.spheres = [];
        view.segments = [];
        view.skeletonDirty = true;
        changed(view);
      }
    }
    newEvents.push(e);
    if (newEvents.length > MAX_EVENTS) newEvents.shift();
    schedule();
  }

  // The page reads the snapshots and the events; the per-frame channels
  // (/hammer/scene, /hammer/confidences) are Foxglove's.
  const handlers = {
    "/hammer/view": onView,
    "/hammer/events": onEvent,
  };

  // ------------------------------------------------------------ drawing

  // Which panels are in sight: one out of it keeps its data and is drawn
  // whole when it comes back.
  const visibility = new IntersectionObserver((entries) => {
    for (const entry of entries) {
      const view = panels.get(entry.target);
      view.visible = entry.isIntersecting;
      if (!view.visible) continue;
      view.skeletonDirty = true;
      view.plotDirty = true;
      view.drawnTo = null;
      changed(view);
    }
  });

  function changed(view) {
    dirty.add(view);
    schedule();
  }

  // One animation frame for everything that arrived since the last one, at
  // most RENDER_HZ a second, and none while nothing arrives.
  function schedule() {
    if (renderQueued) return;
    renderQueued = true;
    const wait = lastRender + 1000 / RENDER_HZ - performance.now();
    if (wait > 0) setTimeout(() => requestAnimationFrame(render), wait);
    else requestAnimationFrame(render);
  }

  function render(now) {
    renderQueued = false;
    lastRender = now;
    for (const view of dirty) {
      if (!view.visible) continue;
      if (view.skeletonDirty) drawSkeleton(view);
      view.skeletonDirty = false;
      if (view.plotDirty) drawPlot(view);
      view.plotDirty = false;
    }
    dirty.clear();
    if (newEvents.length && now - lastListed >= 1000 / EVENTS_HZ) {
      listEvents(newEvents);
      newEvents = [];
      lastListed = now;
      document.body.dataset.events = String(events);
    } else if (newEvents.length) {
      schedule();  // listed by a later frame
    }
    document.body.dataset.frames = String(frames);
  }

  // The events of one frame, newest first, in one insertion.
  function listEvents(batch) {
    const list = document.getElementById("events");
    const items = document.createDocumentFragment();
    for (let i = batch.length - 1; i >= 0; --i) {
      const e = batch[i];
      const item = document.createElement("li");
      item.className = e.kind;
      item.dataset.body = String(e.body);
      let text = e.time.toFixed(2) + " s  body " + e.body + "  " + e.kind + "  " + e.label;
      if (typeof e.confidence === "number") text += "  " + e.confidence.toFixed(2);
      item.textContent = text;
      items.appendChild(item);
    }
    list.insertBefore(items, list.firstChild);
    for (let n = list.children.length; n > MAX_EVENTS; --n) list.removeChild(list.lastChild);
  }

  // Front view of the camera frame: x to the right, y up, 2.4 m tall.
  function drawSkeleton(view) {
    const c = view.skeleton;
    const g = view.skeletonContext;
    g.fillStyle = BACKGROUND;
    g.fillRect(0, 0, c.width, c.height);
    const points = view.spheres;
    view.node.dataset.drawn = String(points.length);
    if (!points.length) return;
    let cx = 0;
    let cy = 0;
    for (const p of points) {
      cx += p.x;
      cy += p.y;
    }
    cx /= points.length;
    cy /= points.length;
    const scale = c.height / 2.4;
    const sx = (p) => c.width / 2 + (p.x - cx) * scale;
    const sy = (p) => c.height / 2 - (p.y - cy) * scale;
    g.strokeStyle = colourOf(view.body);
    g.lineWidth = 4;
    g.lineCap = "round";
    g.beginPath();
    for (let i = 0; i + 1 < view.segments.length; i += 2) {
      g.moveTo(sx(view.segments[i]), sy(view.segments[i]));
      g.lineTo(sx(view.segments[i + 1]), sy(view.segments[i + 1]));
    }
    g.stroke();
    // The joints as one path: one fill for all of them.
    g.fillStyle = "#1d2430";
    g.beginPath();
    for (const p of points) {
      g.moveTo(sx(p) + 4, sy(p));
      g.arc(sx(p), sy(p), 4, 0, 2 * Math.PI);
    }
    g.fill();
  }

  // The plot's geometry: the area the lines are drawn in, and its scales.
  const PLOT_LEFT = 34;
  const PLOT_TOP = 6;
  function plotArea(c) {
    return { left: PLOT_LEFT, right: c.width - 6, top: PLOT_TOP, bottom: c.height - 18 };
  }

  // The scale from 0 (or the lowest score) to the largest score shown,
  // rounded up to a step of a 1-2-5 series: it changes, and the whole plot
  // is redrawn, only when the scores cross a step.
  function scaleOf(view) {
    let lo = 0;
    let hi = 1;
    for (const series of view.series.values()) {
      for (const p of series.points) {
        if (p[1] < lo) lo = p[1];
        if (p[1] > hi) hi = p[1];
      }
    }
    const nice = (v) => {
      const step = Math.pow(10, Math.floor(Math.log10(v)));
      for (const m of [1, 2, 5]) if (m * step >= v) return m * step;
      return 10 * step;
    };
    const scale = { lo: lo < 0 ? -nice(-lo) : 0, hi: nice(hi) };
    const old = view.scale;
    return old && old.lo === scale.lo && old.hi === scale.hi ? old : scale;
  }

  function drawPlot(view) {
    const c = view.plot;
    const g = view.plotContext;
    const a = plotArea(c);
    const perSecond = (a.right - a.left) / PLOT_SECONDS;
    const scale = scaleOf(view);
    const t = view.latest;
    const y = (v) => a.bottom - ((v - scale.lo) / (scale.hi - scale.lo)) * (a.bottom - a.top);
    let from = a.left;  // where the new part starts
    const whole = view.drawnTo === null || scale !== view.scale || t - view.drawnTo >= PLOT_SECONDS;
    if (whole) {
      drawFrame(view, scale, a, y);
      for (const series of view.series.values()) series.drawn = -Infinity;
      view.drawnTo = t;
    } else {
      // Scrolled by whole pixels; the remainder waits for the next frame.
      const shift = Math.floor((t - view.drawnTo) * perSecond);
      if (shift <= 0) return;
      view.drawnTo += shift / perSecond;
      const width = a.right - a.left;
      g.drawImage(c, a.left + shift, 0, width - shift, a.bottom + 1, a.left, 0, width - shift, a.bottom + 1);
      from = a.right - shift;
      g.fillStyle = BACKGROUND;
      g.fillRect(from, 0, shift, a.bottom + 1);
      drawGrid(g, scale, a, y, from, a.right);
    }
    const x = (time) => a.right - (view.drawnTo - time) * perSecond;
    // The new part only: each line from its last point drawn to its newest.
    g.save();
    g.beginPath();
    g.rect(from, 0, a.right - from, a.bottom + 1);
    g.clip();
    g.lineWidth = 1.5;
    let points = 0;
    for (const series of view.series.values()) {
      const p = series.points;
      points += p.length;
      let i = p.length;
      while (i > 0 && p[i - 1][0] > series.drawn) --i;
      if (i === p.length) continue;
      g.strokeStyle = series.colour;
      g.beginPath();
      const first = Math.max(0, i - 1);
      g.moveTo(x(p[first][0]), y(p[first][1]));
      for (let k = first + 1; k < p.length; ++k) g.lineTo(x(p[k][0]), y(p[k][1]));
      if (p.length === 1) g.lineTo(x(p[0][0]) + 1, y(p[0][1]));
      g.stroke();
      series.drawn = p[p.length - 1][0];
    }
    g.restore();
    // The clock under the plot.
    g.fillStyle = BACKGROUND;
    g.fillRect(a.left, a.bottom + 1, c.width - a.left, c.height - a.bottom - 1);
    g.fillStyle = "#6b7480";
    g.font = "11px system-ui, sans-serif";
    g.fillText("last " + PLOT_SECONDS + " s, to " + t.toFixed(1) + " s", a.left, c.height - 4);
    view.pointCount = points;
    view.node.dataset.points = String(points);
  }

  // The whole plot: background, scale, grid.
  function drawFrame(view, scale, a, y) {
    const c = view.plot;
    const g = view.plotContext;
    view.scale = scale;
    g.fillStyle = BACKGROUND;
    g.fillRect(0, 0, c.width, c.height);
    g.fillStyle = "#6b7480";
    g.font = "11px system-ui, sans-serif";
    for (const v of [scale.lo, (scale.lo + scale.hi) / 2, scale.hi]) g.fillText(v.toFixed(1), 2, y(v) + 4);
    drawGrid(g, scale, a, y, a.left, a.right);
  }

  function drawGrid(g, scale, a, y, from, to) {
    g.strokeStyle = "#d8dde3";
    g.lineWidth = 1;
    g.beginPath();
    for (const v of [scale.lo, (scale.lo + scale.hi) / 2, scale.hi]) {
      const at = Math.round(y(v)) + 0.5;
      g.moveTo(from, at);
      g.lineTo(to, at);
    }
    g.stroke();
  }

  // ------------------------------------------------------------ teaching

  async function control(line) {
    try {
      const response = await fetch("/control", { method: "POST", body: line, headers: { "Content-Type": "text/plain" } });
      if (response.status === 404) return { ok: false, text: "teaching is not available in this run" };
      return await response.json();
    } catch (error) {
      return { ok: false, text: String(error) };
    }
  }

  function wireTeaching(view) {
    const start = view.node.querySelector(".teach-start");
    const done = view.node.querySelector(".teach-done");
    const cancel = view.node.querySelector(".teach-cancel");
    const reply = view.node.querySelector(".teach-reply");
    const show = (r) => {
      reply.textContent = r.text;
      reply.classList.toggle("error", !r.ok);
    };
    const teaching = (on) => {
      start.hidden = on;
      done.hidden = !on;
      cancel.hidden = !on;
    };
    start.addEventListener("click", async () => {
      const name = (window.prompt("Name of the gesture body " + view.body + " will show (one word):") || "").trim();
      if (!name) return;
      if (/\s/.test(name)) {
        show({ ok: false, text: "a gesture name is one word" });
        return;
      }
      const r = await control("teach " + name + " " + view.body);
      show(r);
      if (r.ok) teaching(true);
    });
    done.addEventListener("click", async () => {
      show(await control("done"));
      teaching(false);
    });
    cancel.addEventListener("click", async () => {
      show(await control("cancel"));
      teaching(false);
    });
  }

  // ------------------------------------------------------------ the protocol

  function onText(ws, message) {
    if (message.op === "serverInfo") {
      document.getElementById("server").textContent = message.name;
    } else if (message.op === "advertise") {
      const subscriptions = [];
      for (const channel of message.channels) {
        if (!handlers[channel.topic] || subscribedChannels.has(channel.id)) continue;
        const id = nextSubscription++;
        topics.set(id, channel.topic);
        subscribedChannels.set(channel.id, id);
        subscriptions.push({ id: id, channelId: channel.id });
      }
      if (subscriptions.length) ws.send(JSON.stringify({ op: "subscribe", subscriptions: subscriptions }));
    } else if (message.op === "unadvertise") {
      for (const channel of message.channelIds) {
        topics.delete(subscribedChannels.get(channel));
        subscribedChannels.delete(channel);
      }
    } else if (message.op === "status") {
      console.log("server status", message.level, message.message);
    }
  }

  function onBinary(buffer) {
    const view = new DataView(buffer);
    if (view.byteLength < 13 || view.getUint8(0) !== 0x01) return;
    const topic = topics.get(view.getUint32(1, true));
    if (!topic) return;
    handlers[topic](JSON.parse(decoder.decode(new Uint8Array(buffer, 13))));
  }

  function connect() {
    const ws = new WebSocket("ws://" + location.host + "/", [SUBPROTOCOL]);
    ws.binaryType = "arraybuffer";
    ws.onopen = () => setState("live", "live");
    ws.onclose = () => setState("closed", "stream ended");
    ws.onmessage = (m) => (typeof m.data === "string" ? onText(ws, JSON.parse(m.data)) : onBinary(m.data));
  }

  connect();
})();
