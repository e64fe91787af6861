// The report pages' script and style: a transport (the <audio> element, or a clock where the music does not play),
// the conductor on a canvas, beat timelines and line plots with axes, and sortable tables. Plain ES2017, no network.
#include "report/ReportPage.h"

namespace ictus::cli
{

const char* reportStyle()
{
    return R"CSS(
body{font-family:system-ui,sans-serif;margin:1.5em 2em;max-width:1060px;color:#222;background:#fff}
h1{font-size:1.5em;margin:.2em 0}h2{font-size:1.15em;margin:1.4em 0 .3em}p{margin:.4em 0;line-height:1.4}
canvas{display:block;margin:.3em 0}.player{display:flex;gap:1.5em;align-items:flex-start;flex-wrap:wrap}.player>div{flex:1 1 380px}
.player>div:first-child{flex:0 0 auto}.figures{font-size:.92em}
.player>div:first-child{max-width:440px}.transport{display:flex;flex-wrap:wrap;gap:.8em;align-items:center;margin:.4em 0 .8em}.transport button{font-size:1em;padding:.3em 1.2em;min-width:6em}
.time{font-variant-numeric:tabular-nums;min-width:9em}.note{color:#a33}
table{border-collapse:collapse;font-variant-numeric:tabular-nums}td,th{border:1px solid #ccc;padding:4px 8px;text-align:right}
td:first-child,th:first-child{text-align:left}th{background:#f4f4f4}table.sortable th{cursor:pointer;user-select:none}
table.sortable th::after{content:" \2195";color:#aaa}table.sortable th.up::after{content:" \25B2";color:#222}
table.sortable th.down::after{content:" \25BC";color:#222}.figures td:first-child{color:#555}#ictus-errors{color:#a00}
)CSS";
}

const char* reportScript()
{
    return R"JS(
"use strict";
const ictusState = { errors: [], t: 0, frame: -1, clock: "stopped", audio: "none", figures: [] };
function ictusPublish() {
  const s = document.getElementById("ictus-status");
  if (s) s.textContent = "errors=" + ictusState.errors.length + " t=" + ictusState.t.toFixed(3) + " frame=" + ictusState.frame
    + " clock=" + ictusState.clock + " audio=" + ictusState.audio + " figures=" + ictusState.figures.map(r => r.map(Math.round).join(",")).join(";");
}
function ictusError(message) {
  ictusState.errors.push(String(message));
  const list = document.getElementById("ictus-errors");
  if (list) { list.hidden = false; const li = document.createElement("li"); li.textContent = message; list.appendChild(li); }
  ictusPublish();
}
window.addEventListener("error", e => ictusError("script error: " + e.message + (e.lineno ? " (line " + e.lineno + ")" : "")));
window.addEventListener("unhandledrejection", e => ictusError("script error: " + (e.reason && e.reason.message || e.reason)));

const BONES = [[0,1],[0,2],[1,3],[2,4],[5,6],[5,7],[7,9],[6,8],[8,10],[11,12],[5,11],[6,12]];
const WRISTS = [9, 10];
const clamp = (v, lo, hi) => Math.min(hi, Math.max(lo, v));

/** A canvas sized in CSS pixels, drawn at the screen's resolution. */
function surface(canvas) {
  const w = +canvas.getAttribute("width"), h = +canvas.getAttribute("height"), r = window.devicePixelRatio || 1;
  canvas.style.width = w + "px"; canvas.style.height = h + "px"; canvas.width = Math.round(w * r); canvas.height = Math.round(h * r);
  const ctx = canvas.getContext("2d"); ctx.setTransform(r, 0, 0, r, 0, 0);
  return { canvas, ctx, w, h, r };
}
/** An offscreen layer of the same size, for what does not move. */
function layer(s) {
  const c = document.createElement("canvas"); c.width = s.canvas.width; c.height = s.canvas.height;
  const ctx = c.getContext("2d"); ctx.setTransform(s.r, 0, 0, s.r, 0, 0); return { canvas: c, ctx };
}
function blit(s, base) { s.ctx.save(); s.ctx.setTransform(1, 0, 0, 1, 0, 0); s.ctx.drawImage(base.canvas, 0, 0); s.ctx.restore(); }

/** Round tick positions between lo and hi, about `count` of them, and their labels. */
function ticks(lo, hi, count) {
  const raw = (hi - lo) / Math.max(1, count), p = Math.pow(10, Math.floor(Math.log10(raw || 1))), m = raw / p;
  const step = (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p, digits = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
  const out = [];
  for (let k = Math.ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; ++k) out.push({ v: k * step, label: (k * step).toFixed(digits) });
  return out;
}

/** Text shortened with an ellipsis to fit a width in the context's font. */
function fit(ctx, text, width) {
  if (ctx.measureText(text).width <= width) return text;
  let n = text.length; while (n > 1 && ctx.measureText(text.slice(0, n) + "\u2026").width > width) --n;
  return text.slice(0, n) + "\u2026";
}

/** The time axis along the bottom of a plot area: ticks, labels and the axis title. */
function timeAxis(ctx, area, lo, hi, title) {
  ctx.strokeStyle = "#444"; ctx.fillStyle = "#333"; ctx.lineWidth = 1; ctx.font = "11px sans-serif"; ctx.textAlign = "center";
  const y = area.y + area.h + 0.5;
  ctx.beginPath(); ctx.moveTo(area.x, y); ctx.lineTo(area.x + area.w, y); ctx.stroke();
  for (const t of ticks(lo, hi, Math.max(2, Math.floor(area.w / 70)))) {
    const x = Math.round(area.x + (t.v - lo) / (hi - lo) * area.w) + 0.5;
    ctx.strokeStyle = "#eee"; ctx.beginPath(); ctx.moveTo(x, area.y); ctx.lineTo(x, y - 1); ctx.stroke();
    ctx.strokeStyle = "#444"; ctx.beginPath(); ctx.moveTo(x, y); ctx.lineTo(x, y + 5); ctx.stroke();
    ctx.fillText(t.label, x, y + 17);
  }
  ctx.fillText(title, area.x + area.w / 2, y + 32);
}

/** Plays a piece: follows the <audio> element while its time advances, else a clock, so the page moves either way. */
class Transport {
  constructor(spec) {
    this.duration = spec.duration; this.offset = spec.offset || 0; this.views = []; this.t = 0; this.playing = false;
    this.source = "stopped"; this.dirty = true; this.primary = !!spec.primary; this.clockOnly = !!spec.clockOnly;
    this.button = document.getElementById(spec.button); this.time = document.getElementById(spec.time);
    this.note = spec.note ? document.getElementById(spec.note) : null;
    this.audio = spec.audio ? document.getElementById(spec.audio) : null;
    if (this.button) this.button.addEventListener("click", () => this.playing ? this.pause() : this.play());
    const a = this.audio;
    if (a) {
      a.addEventListener("play", () => this.play(true));
      a.addEventListener("pause", () => { if (!a.error) this.pause(true); }); // a file that fails pauses it: the clock goes on
      a.addEventListener("seeked", () => { const at = a.currentTime - this.offset; if (Math.abs(at - this.position()) > 0.1) this.seek(at, true); });
      const failed = () => this.say("The music (" + a.getAttribute("src").slice(0, 80) + ") cannot be played here"
        + " (" + (a.error && a.error.message || "not found or not a format this browser plays") + "); the conductor moves by the clock."
        + " Keep the audio file where the report says, or write the report with --report-audio embed.");
      a.addEventListener("error", failed);
      if (a.error) failed(); // failed before the page's script was listening
    }
    let lastFrame = 0;
    const frame = () => { lastFrame = performance.now(); this.tick(); requestAnimationFrame(frame); };
    requestAnimationFrame(frame);
    setInterval(() => { if (performance.now() - lastFrame > 100) this.tick(); }, 33); // where frames are not drawn (headless, hidden)
  }
  say(text) { if (this.note) this.note.textContent = text; }
  audioTime() { const a = this.audio; return a && !this.clockOnly && !a.paused && !a.error && a.readyState >= 2 ? a.currentTime - this.offset : NaN; }
  position() {
    if (!this.playing) return this.t;
    const now = performance.now(), at = this.audioTime();
    if (!isNaN(at) && at !== this.heard) { this.heard = at; this.heardAt = now; this.base = at; this.baseAt = now; }
    this.source = now - this.heardAt < 500 ? "audio" : "clock";
    return this.base + (now - this.baseAt) / 1000;
  }
  play(fromAudio) {
    if (this.playing) return;
    if (this.t >= this.duration - 1e-3) this.t = 0;
    this.playing = true; this.base = this.t; this.baseAt = performance.now(); this.heard = NaN; this.heardAt = -1e9;
    const a = this.audio;
    const outside = a && (a.currentTime < this.offset || a.currentTime > this.offset + this.duration);
    if (a && (!fromAudio || outside)) try { a.currentTime = this.offset + this.t; } catch (e) { /* not loaded yet */ }
    if (a && !fromAudio) {
      const p = a.play();
      if (p && p.catch) p.catch(e => this.say("The music is not playing (" + e.message + "); the conductor moves by the clock."));
    }
    this.dirty = true;
  }
  pause(fromAudio) {
    if (!this.playing) return;
    this.t = clamp(this.position(), 0, this.duration); this.playing = false; this.source = "stopped"; this.dirty = true;
    if (this.audio && !fromAudio && !this.audio.paused) this.audio.pause();
  }
  seek(t, fromAudio) {
    this.t = clamp(t, 0, this.duration); this.base = this.t; this.baseAt = performance.now(); this.heard = NaN; this.dirty = true;
    if (this.audio && !fromAudio) try { this.audio.currentTime = this.offset + this.t; } catch (e) { /* not loaded yet */ }
  }
  tick() {
    if (this.playing) { this.t = clamp(this.position(), 0, this.duration); if (this.t >= this.duration) this.pause(); this.dirty = true; }
    if (!this.dirty) return;
    this.dirty = false;
    for (const v of this.views) v.draw(this.t);
    if (this.time) this.time.textContent = this.t.toFixed(1) + " s / " + this.duration.toFixed(1) + " s";
    if (this.button) this.button.textContent = this.playing ? "Pause" : "Play";
    if (this.primary) { ictusState.t = this.t; ictusState.clock = this.source; ictusState.audio = this.audioState(); ictusPublish(); }
  }
  audioState() {
    const a = this.audio;
    return !a ? "none" : a.error ? "error" : a.readyState < 2 ? "loading" : a.paused ? "paused" : "playing";
  }
}

/** Motion from the page's data: frames x 13 x (x, y), integers in 1/10000 of the unit square. */
function joint(m, f, j) { const i = (f * 13 + j) * 2; return [m.xy[i] / 1e4, m.xy[i + 1] / 1e4]; }
function jointAt(m, frame, j) {
  const f = clamp(frame, 0, m.frames - 1), f0 = Math.floor(f), f1 = Math.min(f0 + 1, m.frames - 1), a = f - f0;
  const p = joint(m, f0, j), q = joint(m, f1, j); return [p[0] * (1 - a) + q[0] * a, p[1] * (1 - a) + q[1] * a];
}

/** The conductors, one square cell each, drawn as the video draws them: limbs as blue ellipses, red wrist trails. */
class ConductorView {
  constructor(spec, motions, transport) {
    this.s = surface(document.getElementById(spec.canvas)); this.figures = spec.figures; this.motions = motions;
    this.beats = spec.beats || []; this.transport = transport; this.cells = [];
    const n = this.figures.length, label = 22, pad = 6;
    const size = Math.min(this.s.h - label - 2 * pad, this.s.w / n - 2 * pad);
    this.figures.forEach((f, k) => this.cells.push({ x: pad + k * (this.s.w / n) + (this.s.w / n - 2 * pad - size) / 2, y: label + pad, size }));
    if (transport.primary) {
      const r = this.s.canvas.getBoundingClientRect();
      ictusState.figures = this.cells.map(c => [r.left + window.scrollX + c.x, r.top + window.scrollY + c.y, c.size, c.size]);
    }
  }
  draw(t) {
    const ctx = this.s.ctx; ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, this.s.w, this.s.h);
    let flash = 0;
    for (const b of this.beats) if (t >= b && t - b < 0.15) flash = 1 - (t - b) / 0.15;
    this.figures.forEach((fig, k) => {
      const c = this.cells[k], m = this.motions[fig.motion], frame = t * m.fps, u = c.size / 600;
      const px = p => [c.x + p[0] * c.size, c.y + p[1] * c.size];
      ctx.lineWidth = flash > 0 ? 4 : 1; ctx.strokeStyle = flash > 0 ? "rgba(255,140,0," + flash + ")" : "#ddd";
      ctx.strokeRect(c.x - 3, c.y - 3, c.size + 6, c.size + 6);
      ctx.fillStyle = "#333"; ctx.font = "13px sans-serif"; ctx.textAlign = "center"; ctx.fillText(fig.name, c.x + c.size / 2, c.y - 9);
      ctx.save(); ctx.beginPath(); ctx.rect(c.x, c.y, c.size, c.size); ctx.clip();
      const now = Math.floor(frame), trail = 30;
      ctx.lineWidth = Math.max(1, 2 * u);
      for (let i = 0; i < trail; ++i) {
        const f = now - trail + i; if (f < 0) continue;
        const a = i / trail; ctx.strokeStyle = "rgb(255," + Math.round(41 * a + 255 * (1 - a)) + "," + Math.round(51 * a + 255 * (1 - a)) + ")";
        for (const w of WRISTS) { const p = px(joint(m, f, w)); ctx.beginPath(); ctx.arc(p[0], p[1], Math.max(1.5, 2 * u), 0, 2 * Math.PI); ctx.stroke(); }
      }
      ctx.fillStyle = fig.colour || "rgb(0,128,255)";
      for (const [i, j] of BONES) {
        const a = px(jointAt(m, frame, i)), b = px(jointAt(m, frame, j)), dx = b[0] - a[0], dy = b[1] - a[1];
        ctx.beginPath();
        ctx.ellipse((a[0] + b[0]) / 2, (a[1] + b[1]) / 2, Math.max(Math.hypot(dx, dy) / 2, 0.5), Math.max(2, 3 * u), Math.atan2(dy, dx), 0, 2 * Math.PI);
        ctx.fill();
      }
      for (const w of WRISTS) {
        const p = px(jointAt(m, frame, w));
        ctx.fillStyle = "#fff"; ctx.beginPath(); ctx.arc(p[0], p[1], Math.max(5, 13.5 * u), 0, 2 * Math.PI); ctx.fill();
        ctx.strokeStyle = "rgb(255,41,51)"; ctx.lineWidth = Math.max(1.5, 2 * u);
        for (const r of [Math.max(1.5, 2 * u), Math.max(4, 10 * u)]) { ctx.beginPath(); ctx.arc(p[0], p[1], r, 0, 2 * Math.PI); ctx.stroke(); }
      }
      ctx.restore();
      if (this.transport.primary && k === 0) ictusState.frame = Math.min(now, m.frames - 1);
    });
  }
}

/** Beats as ticks in labelled rows over a time axis in seconds, with the playhead; a click seeks there. */
class TimelineView {
  constructor(spec, transport) {
    const s = this.s = surface(document.getElementById(spec.canvas)); this.transport = transport; this.duration = spec.duration;
    const base = this.base = layer(s), ctx = base.ctx;
    ctx.font = "12px sans-serif";
    const labels = spec.rows.map(row => fit(ctx, row.label, 300)), widest = Math.max(100, ...labels.map(l => ctx.measureText(l).width));
    const a = this.area = { x: widest + 16, y: 6, w: s.w - widest - 36, h: spec.rows.length * 24 };
    ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, s.w, s.h);
    timeAxis(ctx, a, 0, this.duration, "time (s)");
    spec.rows.forEach((row, k) => {
      const y = a.y + k * 24;
      ctx.fillStyle = "#333"; ctx.font = "12px sans-serif"; ctx.textAlign = "right"; ctx.fillText(labels[k], a.x - 8, y + 16);
      ctx.strokeStyle = row.colour; ctx.lineWidth = 1.5;
      ctx.beginPath();
      for (const t of row.times) { const x = a.x + t / this.duration * a.w; ctx.moveTo(x, y + 3); ctx.lineTo(x, y + 21); }
      ctx.stroke();
    });
    if (transport) s.canvas.style.cursor = "pointer";
    s.canvas.addEventListener("click", e => {
      const r = s.canvas.getBoundingClientRect(), t = (e.clientX - r.left - a.x) / a.w * this.duration;
      if (transport && t >= 0 && t <= this.duration) transport.seek(t);
    });
    if (transport) transport.views.push(this); else this.draw(0);
  }
  draw(t) {
    const ctx = this.s.ctx, a = this.area; blit(this.s, this.base);
    if (!this.transport) return;
    const x = a.x + clamp(t / this.duration, 0, 1) * a.w;
    ctx.strokeStyle = "#e0218a"; ctx.lineWidth = 2; ctx.beginPath(); ctx.moveTo(x, a.y - 4); ctx.lineTo(x, a.y + a.h + 4); ctx.stroke();
  }
}

/** Curves over a horizontal axis (time in seconds, or training steps) with a labelled value axis, a legend and, when
    played, a playhead with each curve's value marked. */
class PlotView {
  constructor(spec, motions, transport) {
    const s = this.s = surface(document.getElementById(spec.canvas)); this.transport = transport;
    this.series = spec.series.map(c => {
      if (c.values) return { label: c.label, colour: c.colour, xs: c.xs, ys: c.values.map(v => spec.log ? Math.log10(Math.max(v, 1e-12)) : v) };
      const m = motions[c.motion], ys = [], xs = [];
      for (let f = 0; f < m.frames; ++f) { xs.push(f / m.fps); ys.push(joint(m, f, c.joint)[c.axis]); }
      return { label: c.label, colour: c.colour, xs, ys };
    });
    let xlo = Infinity, xhi = -Infinity, ylo = Infinity, yhi = -Infinity;
    for (const c of this.series) for (let i = 0; i < c.xs.length; ++i) {
      xlo = Math.min(xlo, c.xs[i]); xhi = Math.max(xhi, c.xs[i]); ylo = Math.min(ylo, c.ys[i]); yhi = Math.max(yhi, c.ys[i]);
    }
    if (spec.x0 !== undefined) xlo = spec.x0;
    if (spec.x1 !== undefined) xhi = spec.x1;
    if (!(xhi > xlo)) xhi = xlo + 1;
    const span = Math.max(yhi - ylo, 1e-3); ylo -= 0.08 * span; yhi += 0.08 * span;
    Object.assign(this, { xlo, xhi, ylo, yhi, down: !!spec.down });
    const a = this.area = { x: 70, y: 28, w: s.w - 90, h: s.h - 28 - 44 };
    const base = this.base = layer(s), ctx = base.ctx;
    ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, s.w, s.h);
    timeAxis(ctx, a, xlo, xhi, spec.xLabel);
    ctx.font = "11px sans-serif"; ctx.textAlign = "right";
    for (const t of ticks(ylo, yhi, Math.max(2, Math.floor(a.h / 35)))) {
      const y = Math.round(this.py(t.v)) + 0.5;
      ctx.strokeStyle = "#eee"; ctx.beginPath(); ctx.moveTo(a.x, y); ctx.lineTo(a.x + a.w, y); ctx.stroke();
      ctx.strokeStyle = "#444"; ctx.beginPath(); ctx.moveTo(a.x - 5, y); ctx.lineTo(a.x, y); ctx.stroke();
      ctx.fillStyle = "#333"; ctx.fillText(spec.log ? Number(Math.pow(10, t.v).toPrecision(2)).toString() : t.label, a.x - 8, y + 4);
    }
    ctx.strokeStyle = "#444"; ctx.beginPath(); ctx.moveTo(a.x + 0.5, a.y); ctx.lineTo(a.x + 0.5, a.y + a.h); ctx.stroke();
    ctx.save(); ctx.translate(14, a.y + a.h / 2); ctx.rotate(-Math.PI / 2); ctx.textAlign = "center"; ctx.fillText(spec.yLabel, 0, 0); ctx.restore();
    ctx.save(); ctx.beginPath(); ctx.rect(a.x, a.y, a.w, a.h); ctx.clip();
    for (const c of this.series) this.curve(ctx, c);
    ctx.restore();
    let lx = a.x; ctx.textAlign = "left"; ctx.font = "12px sans-serif";
    for (const c of this.series) {
      ctx.fillStyle = c.colour; ctx.fillRect(lx, 8, 18, 4); ctx.fillStyle = "#333"; ctx.fillText(c.label, lx + 24, 14);
      lx += 40 + ctx.measureText(c.label).width;
    }
    if (transport) transport.views.push(this); else this.draw(0);
  }
  px(x) { return this.area.x + (x - this.xlo) / (this.xhi - this.xlo) * this.area.w; }
  py(y) { const f = (y - this.ylo) / (this.yhi - this.ylo); return this.area.y + (this.down ? f : 1 - f) * this.area.h; }
  /** A curve with at most two points per pixel column (the column's lowest and highest), so long pieces stay exact. */
  curve(ctx, c) {
    ctx.strokeStyle = c.colour; ctx.lineWidth = 1.3; ctx.beginPath();
    let column = NaN, lo = 0, hi = 0, first = true;
    const flush = () => { if (isNaN(column)) return; const y0 = this.py(lo), y1 = this.py(hi);
      if (first) { ctx.moveTo(column, y0); first = false; } else ctx.lineTo(column, y0); if (y1 !== y0) ctx.lineTo(column, y1); };
    for (let i = 0; i < c.xs.length; ++i) {
      const x = Math.round(this.px(c.xs[i]));
      if (x !== column) { flush(); column = x; lo = hi = c.ys[i]; } else { lo = Math.min(lo, c.ys[i]); hi = Math.max(hi, c.ys[i]); }
    }
    flush(); ctx.stroke();
  }
  draw(t) {
    blit(this.s, this.base);
    if (!this.transport) return;
    const ctx = this.s.ctx, a = this.area, x = this.px(t);
    ctx.strokeStyle = "#e0218a"; ctx.lineWidth = 2; ctx.beginPath(); ctx.moveTo(x, a.y); ctx.lineTo(x, a.y + a.h); ctx.stroke();
    for (const c of this.series) {
      const i = clamp(Math.round(t * (c.xs.length - 1) / Math.max(1e-9, c.xs[c.xs.length - 1])), 0, c.xs.length - 1);
      ctx.fillStyle = c.colour; ctx.beginPath(); ctx.arc(x, this.py(c.ys[i]), 4, 0, 2 * Math.PI); ctx.fill();
    }
  }
}

/** Sorts a table's body rows by the clicked column: numbers by data-v (blank last), else by text; again reverses. */
function sortable(table) {
  const heads = Array.from(table.tHead.rows[0].cells);
  heads.forEach((th, k) => th.addEventListener("click", () => {
    const dir = th.classList.contains("up") ? -1 : 1;
    heads.forEach(h => h.classList.remove("up", "down")); th.classList.add(dir > 0 ? "up" : "down");
    const key = row => { const c = row.cells[k]; return c.dataset.v !== undefined ? (c.dataset.v === "" ? NaN : +c.dataset.v) : c.textContent; };
    const rows = Array.from(table.tBodies[0].rows).sort((a, b) => {
      const x = key(a), y = key(b);
      if (typeof x === "number") return isNaN(x) ? 1 : isNaN(y) ? -1 : dir * (x - y);
      return dir * String(x).localeCompare(String(y));
    });
    for (const r of rows) table.tBodies[0].appendChild(r);
  }));
}

document.addEventListener("DOMContentLoaded", () => {
  const data = JSON.parse(document.getElementById("ictus-data").textContent);
  const hash = new URLSearchParams(location.hash.slice(1));
  for (const spec of data.transports || []) {
    const transport = new Transport(Object.assign({ clockOnly: hash.has("clock") }, spec)); // #clock: the clock leads (tests)
    for (const v of spec.views) {
      if (v.type === "conductor") transport.views.push(new ConductorView(v, data.motions, transport));
      else if (v.type === "timeline") new TimelineView(v, transport);
      else new PlotView(v, data.motions, transport);
    }
    if (hash.has("t")) transport.seek(+hash.get("t"));
    if (hash.has("play")) transport.play();
    transport.tick();
  }
  for (const v of data.plots || []) v.type === "timeline" ? new TimelineView(v, null) : new PlotView(v, data.motions, null);
  document.querySelectorAll("table.sortable").forEach(sortable);
  if (hash.has("sort")) document.querySelectorAll("table.sortable").forEach(t => { const th = t.tHead.rows[0].cells[+hash.get("sort")]; if (th) th.click(); });
  ictusPublish();
});
)JS";
}

} // namespace ictus::cli
