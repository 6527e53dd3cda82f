// The live view (docs/dashboard.md). Data arrive as Server-Sent Events from deploy/dashboard:
//   loop         buckets of N periods: per joint [min, max] of q, q_d, e, tau; latency p50/p99 (µs);
//                each deadline miss with its cause (host | loop) and source (the active's id)
//   controllers  the rows deploy/swap --list prints, the plant's swap/failover events, the laws
//   status       sim time, periods, misses, lost samples, safe stop, and once ended the reason
//   history      first on every connection: what the server holds so far
// Plots are uPlot (npm), redrawn at most 10 times a second over a rolling window; min and max of a
// bucket are drawn as a band, so a one-period spike is never lost. After the run the page loads
// /api/run (the whole run from trace.csv and report.json) and shows it all.
"use strict";

const WINDOW_S = 10;          // the rolling window while the run goes on
const JOINTS = [1, 2, 3, 4];
const COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"];
const state = { buckets: [], misses: [], latency: null, ended: false, wholeRun: false, dirty: true,
                controllers: null, status: null };
const plots = {};

function el(tag, attrs = {}, text) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  return e;
}

function bandSeries(label, color) {
  return [{ label: label + " max", stroke: color, width: 1 }, { label: label + " min", stroke: color, width: 1 }];
}

function makePlot(id, title, series, bands, yLabel) {
  const div = document.getElementById(id);
  const opts = {
    title, width: Math.max(300, div.clientWidth - 4), height: 200,
    scales: { x: { time: false } },
    axes: [{ label: "t [s]" }, { label: yLabel }],
    series: [{ label: "t" }, ...series],
    bands: bands.map(([a, b], i) => ({ series: [a, b], fill: series[a - 1].stroke + "33" })),
    legend: { show: true, live: false },
  };
  const data = [[], ...series.map(() => [])];
  plots[id] = { plot: new uPlot(opts, data, div), div, n: series.length, sources: [] };
}

function setupPlots() {
  for (const j of JOINTS) {
    makePlot(`plot-q${j}`, `joint ${j}: q and q_d`, [...bandSeries("q", "#1f77b4"), ...bandSeries("q_d", "#ff7f0e")],
             [[1, 2], [3, 4]], j === 3 ? "m" : "rad");
  }
  const perJoint = (name) => JOINTS.flatMap((j) => bandSeries(`${name}${j}`, COLORS[j - 1]));
  const bands = JOINTS.map((j) => [2 * j - 1, 2 * j]);
  makePlot("plot-e", "tracking error e = q − q_d", perJoint("e"), bands, "rad | m");
  makePlot("plot-tau", "applied torque τ", perJoint("τ"), bands, "N·m | N");
  makePlot("plot-latency", "loop latency (rolling over 1000 periods)",
           [{ label: "p50", stroke: "#1f77b4", width: 1.5 }, { label: "p99", stroke: "#d62728", width: 1.5 }], [], "µs");
  makePlot("plot-misses", "deadline misses per bucket, by cause and by source",
           [{ label: "host", stroke: "#d62728", width: 1.5 }, { label: "loop", stroke: "#ff7f0e", width: 1.5 }], [],
           "misses");
}

function range(b, name, j, which) {
  const r = b[name];
  return r ? r[j - 1][which] : null;
}

function redraw() {
  if (!state.dirty) return;
  state.dirty = false;
  let buckets = state.buckets;
  if (!state.wholeRun && buckets.length) {
    const tEnd = buckets[buckets.length - 1].t;
    let i = buckets.length - 1;
    while (i > 0 && buckets[i - 1].t >= tEnd - WINDOW_S) i--;
    buckets = buckets.slice(i);
  }
  const xs = buckets.map((b) => b.t);
  for (const j of JOINTS) {
    set(`plot-q${j}`, [xs, ...["q", "qd"].flatMap((c) => [1, 0].map((w) => buckets.map((b) => range(b, c, j, w))))]);
  }
  for (const [id, c] of [["plot-e", "e"], ["plot-tau", "tau"]]) {
    set(id, [xs, ...JOINTS.flatMap((j) => [1, 0].map((w) => buckets.map((b) => range(b, c, j, w))))]);
  }
  if (state.wholeRun && state.latency) {
    const t0 = xs.length ? xs[0] : 0;
    const lat = state.latency.filter((l) => l[0] >= t0);
    set("plot-latency", [lat.map((l) => l[0]), lat.map((l) => l[1]), lat.map((l) => l[2])]);
  } else {
    set("plot-latency", [xs, buckets.map((b) => b.latency_us[0]), buckets.map((b) => b.latency_us[1])]);
  }
  // Misses binned into the buckets shown (a bucket's periods: [k, k + n)), by cause and, one series
  // per controller id as ids appear, by source (the controller that was active).
  const missPlot = plots["plot-misses"];
  for (const m of state.misses) {
    if (!missPlot.sources.includes(m.source)) {
      missPlot.sources.push(m.source);
      missPlot.plot.addSeries({ label: m.source < 0 ? "no active" : `source id ${m.source}`, width: 1, dash: [4, 3],
                                stroke: COLORS[missPlot.sources.length % COLORS.length] });
    }
  }
  const host = buckets.map(() => 0), loop = buckets.map(() => 0);
  const bySource = missPlot.sources.map(() => buckets.map(() => 0));
  let bi = 0;
  for (const m of state.misses) {
    while (bi < buckets.length && buckets[bi].k + buckets[bi].n <= m.k) bi++;
    if (bi >= buckets.length) break;
    if (m.k < buckets[bi].k) continue;
    (m.cause === "host" ? host : loop)[bi]++;
    bySource[missPlot.sources.indexOf(m.source)][bi]++;
  }
  set("plot-misses", [xs, host, loop, ...bySource]);
  renderMissSources();
}

function set(id, data) {
  const p = plots[id];
  p.plot.setData(data);
  // For tests and the curious: how many x points the plot holds, and how many non-null values.
  p.div.dataset.points = String(data[0].length);
  p.div.dataset.values = String(data.slice(1).reduce((n, s) => n + s.filter((v) => v !== null).length, 0));
}

function renderMissSources() {
  const counts = {};
  for (const m of state.misses) {
    const c = (counts[m.source] = counts[m.source] || { host: 0, loop: 0 });
    c[m.cause]++;
  }
  const body = document.querySelector("#miss-sources tbody");
  body.replaceChildren(...Object.entries(counts).map(([id, c]) => {
    const tr = el("tr");
    tr.append(el("td", {}, id === "-1" ? "none active" : id), el("td", {}, c.host), el("td", {}, c.loop));
    return tr;
  }));
}

function renderStatus() {
  const s = state.status;
  if (!s) return;
  const div = document.getElementById("status");
  const parts = [`${s.clock || "?"}`, `t ${Number(s.sim_time_s || 0).toFixed(3)} s`,
                 `periods ${s.periods}${s.periods_total ? "/" + s.periods_total : ""}`,
                 `active id ${s.active_controller ?? "-"}`, `deadline misses ${s.deadline_misses}`];
  if (s.miss_causes) parts.push(`(host ${s.miss_causes.host}, loop ${s.miss_causes.loop})`);
  parts.push(`lost samples ${s.lost_samples}`);
  div.replaceChildren(document.createTextNode(parts.join(" · ") + " · "));
  div.append(el("span", { class: s.safe_stop ? "bad" : "" }, s.safe_stop ? "SAFE STOP" : "no safe stop"));
  div.append(document.createTextNode(" · "));
  div.append(el("span", { id: "run-state", class: s.ended && s.reason && !s.reason.startsWith("completed") ? "bad" : "" },
                s.ended ? `ended: ${s.reason}` : "running"));
  if (s.ended && !state.ended) {
    state.ended = true;
    loadWholeRun();
  }
}

function renderControllers() {
  const c = state.controllers;
  if (!c || !c.rows) return;
  const body = document.querySelector("#controllers tbody");
  body.replaceChildren(...c.rows.map((r) => {
    const tr = el("tr", { class: r.active ? "active" : "", "data-id": r.id, "data-state": r.state });
    tr.append(el("td", {}, r.id), el("td", {}, r.kind), el("td", { class: "state" }, r.state), el("td", {}, r.answers));
    const td = el("td");
    if (c.swaps_enabled && r.running && !r.active) {
      const b = el("button", { type: "button", class: "swap-to", "data-id": r.id }, "swap to");
      b.addEventListener("click", () => swap({ to_id: r.id }, `id ${r.id} (${r.kind})`));
      td.append(b);
    }
    tr.append(td);
    return tr;
  }));
  const select = document.getElementById("law");
  if (select.options.length !== (c.kinds || []).length) {
    select.replaceChildren(...(c.kinds || []).map((k) => el("option", { value: k }, k)));
  }
  document.getElementById("start-law").disabled = !c.swaps_enabled;
  const events = document.querySelector("#events tbody");
  events.replaceChildren(...(c.events || []).map((e) => {
    const tr = el("tr", { class: "event" });
    // The bumpless measure (docs/deployment.md): max |Δτ| in the 500 periods after the switch over
    // the laws' own level; null while those periods have not all run.
    const ratio = e.smoothness && e.smoothness.ratio;
    const who = (id, kind) => `${id}${kind ? " (" + kind + ")" : ""}`;
    tr.append(el("td", {}, e.kind), el("td", {}, e.period),
              el("td", {}, `${who(e.from, e.from_kind)} → ${who(e.to, e.to_kind)}`),
              el("td", {}, Array.isArray(ratio) ? ratio.map((x) => (x === null ? "-" : Number(x).toFixed(2))).join(" / ") : "-"));
    return tr;
  }));
}

async function swap(request, what) {
  const msg = document.getElementById("swap-message");
  msg.className = "message";
  msg.textContent = `asking for a swap to ${what}…`;
  try {
    const r = await fetch("/api/swap", { method: "POST", headers: { "Content-Type": "application/json" },
                                         body: JSON.stringify(request) });
    const answer = await r.json();
    msg.className = "message " + (answer.ok ? "done" : "refused");
    msg.textContent = answer.message || (answer.ok ? "done" : "refused");
  } catch (error) {
    msg.className = "message refused";
    msg.textContent = `the dashboard did not answer: ${error}`;
  }
}

async function loadWholeRun() {
  const r = await fetch("/api/run");
  if (!r.ok) return;
  const run = await r.json();
  state.buckets = run.buckets;
  state.latency = run.latency;
  state.misses = run.miss_events;
  state.wholeRun = true;
  state.dirty = true;
  redraw();
  document.body.dataset.phase = "ended";
}

function onLoop(frame) {
  if (state.wholeRun) return;
  if (frame.buckets.length) {
    state.buckets.push(...frame.buckets);
    // Keep a little more than the window in memory; the server holds the rest.
    const tEnd = state.buckets[state.buckets.length - 1].t;
    let drop = 0;
    while (drop < state.buckets.length && state.buckets[drop].t < tEnd - 2 * WINDOW_S) drop++;
    if (drop > 0) state.buckets.splice(0, drop);
  }
  state.misses.push(...frame.miss_events);
  state.dirty = true;
  if (frame.buckets.length && (document.body.dataset.phase === "connecting" || document.body.dataset.phase === "waiting")) {
    document.body.dataset.phase = "live";
  }
}

async function start() {
  document.getElementById("start-law").addEventListener("click", () => {
    const kind = document.getElementById("law").value;
    swap({ to: kind }, `a new ${kind} controller`);
  });
  setupPlots();
  document.body.dataset.phase = "waiting";
  const source = new EventSource("/api/stream");
  // The stream's first message: what the server holds so far (taken with the subscription, so no
  // bucket published meanwhile is lost). A reconnect sends it again: start over from it.
  source.addEventListener("history", (e) => {
    const history = JSON.parse(e.data);
    if (state.wholeRun) return;
    state.buckets = [];
    state.misses = [];
    onLoop({ buckets: history.buckets || [], miss_events: history.miss_events || [] });
    if (history.controllers) { state.controllers = history.controllers; renderControllers(); }
    if (history.status) { state.status = history.status; renderStatus(); }
  });
  source.addEventListener("loop", (e) => onLoop(JSON.parse(e.data)));
  source.addEventListener("controllers", (e) => { state.controllers = JSON.parse(e.data); renderControllers(); });
  source.addEventListener("status", (e) => { state.status = JSON.parse(e.data); renderStatus(); });
  source.addEventListener("feed_end", (e) => {
    const end = JSON.parse(e.data);
    if (!end.clean && !end.stopping) {
      document.getElementById("swap-message").className = "message refused";
      document.getElementById("swap-message").textContent =
        `the live data source ended (exit ${end.exit}): the plots stop here; see ${end.log}`;
    }
  });
  setInterval(redraw, 100);
}

start();
