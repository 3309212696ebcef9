/* kss747 view: time histories on canvases. Every frame is in the page; where a window holds
   more frames than the chart has pixel columns, each column is drawn as the minimum-to-maximum
   range of its frames, so no peak is lost. Limit violations are marked on each time line. */
(function () {
"use strict";
var KSS = window.KSS;

KSS.ROLES = { aircraft: "#1f6fd1", simulator: "#e07a10", achieved: "#169c52" };
KSS.LEGS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"];
KSS.OVER = "#d0202a";
var PADDING = { left: 48, right: 8, top: 6, bottom: 17 }, PAD = PADDING;
var STRIP = { left: 76, right: 8, top: 6, bottom: 17 };   // room for the limit kinds' names

function fit(canvas) {
  var ratio = window.devicePixelRatio || 1, w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== Math.round(w * ratio) || canvas.height !== Math.round(h * ratio)) {
    canvas.width = Math.round(w * ratio);
    canvas.height = Math.round(h * ratio);
  }
  var ctx = canvas.getContext("2d");
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  return [ctx, w, h];
}

KSS.ticks = function (lo, hi, count) {   // round values from lo to hi, about `count` of them
  var raw = (hi - lo) / Math.max(count, 1), mag = Math.pow(10, Math.floor(Math.log10(raw)));
  var step = [1, 2, 2.5, 5, 10].map(function (m) { return m * mag; })
    .find(function (s) { return s >= raw; });
  var out = [];
  for (var v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) {
    out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  }
  return out;
};

KSS.format = function (v) {   // 4 significant digits, no trailing zeros after the point
  if (v === 0) return "0";
  var a = Math.abs(v);
  if (a >= 1e5 || a < 1e-3) return v.toExponential(2);
  var text = v.toPrecision(Math.max(4, Math.floor(Math.log10(a)) + 1));
  return text.indexOf(".") < 0 ? text : text.replace(/\.?0+$/, "");
};

/* frames k0..k1 of `values` over `width` px of [x0, x0 + width): a polyline, or (more frames
   than half the pixels) per pixel column one bar over the range of its frames and the last
   frame before them, so that the bars join */
KSS.trace = function (ctx, values, k0, k1, x0, width, toY, scale) {
  var n = k1 - k0 + 1;
  if (n <= 2 * width) {
    ctx.beginPath();
    for (var k = k0; k <= k1; k++) {
      var x = x0 + (n > 1 ? (k - k0) * width / (n - 1) : width / 2), y = toY(values[k] * scale);
      if (k === k0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
    }
    ctx.stroke();
    return;
  }
  ctx.fillStyle = ctx.strokeStyle;
  for (var c = 0; c < width; c++) {
    var a = k0 + Math.floor(c * n / width), b = k0 + Math.floor((c + 1) * n / width) - 1;
    var lo = Infinity, hi = -Infinity;
    for (var j = Math.max(k0, a - 1); j <= b; j++) {
      var v = values[j];
      if (v < lo) lo = v;
      if (v > hi) hi = v;
    }
    var top = toY(hi * scale), bottom = toY(lo * scale);
    ctx.fillRect(x0 + c, top - 0.6, 1, Math.max(bottom - top, 0) + 1.2);
  }
};

/* per pixel column of [x0, x0 + width): whether a frame k0..k1 has a limit of `marks` over */
KSS.marked = function (series, kinds, marks, k0, k1, width) {
  var n = k1 - k0 + 1, out = new Uint8Array(width);
  marks.forEach(function (m) {
    var mask = series["limit_" + kinds[m[0]]], bits = m[1];
    for (var k = k0; k <= k1; k++) {
      if (mask[k] & bits) out[Math.min(width - 1, Math.floor((k - k0) * width / n))] = 1;
    }
  });
  return out;
};

KSS.Chart = function (parent, spec, series, info, kinds, onseek) {
  this.spec = spec;
  this.series = series;
  this.kinds = kinds;
  this.dt = info.frame_s;
  var box = document.createElement("div");
  box.className = "chart";
  var title = document.createElement("h3");
  title.textContent = spec.title + " (" + spec.unit + ")";
  title.title = title.textContent;
  this.canvas = document.createElement("canvas");
  this.legend = document.createElement("div");
  this.legend.className = "legend";
  box.append(title, this.canvas, this.legend);
  parent.appendChild(box);
  this.values = this._legend();
  this.range = this._range();
  this.cache = document.createElement("canvas");
  this.key = "";
  var self = this;
  KSS.seeker(this.canvas, function (x) {
    var w = self.canvas.clientWidth - PAD.left - PAD.right;
    return self.t0 + (x - PAD.left) / w * (self.t1 - self.t0);
  }, onseek);
};

KSS.Chart.prototype.colour = function (trace, index) {
  return trace.role === "leg" ? KSS.LEGS[index % 6]
    : trace.role === "achieved" && this.spec.traces[0].role === "leg" ? KSS.LEGS[index % 6]
    : KSS.ROLES[trace.role];
};

KSS.Chart.prototype._legend = function () {
  var self = this;
  return this.spec.traces.map(function (trace, i) {
    var span = document.createElement("span"), swatch = document.createElement("i");
    var value = document.createElement("b");
    swatch.style.background = self.colour(trace, i);
    if (trace.role === "achieved") swatch.style.opacity = "0.6";
    span.append(swatch, trace.label + " ", value);
    self.legend.appendChild(span);
    return value;
  });
};

KSS.Chart.prototype._range = function () {
  var lo = Infinity, hi = -Infinity, s = this.spec, self = this;
  s.traces.forEach(function (trace) {
    var v = self.series[trace.series];
    for (var k = 0; k < v.length; k++) { if (v[k] < lo) lo = v[k]; if (v[k] > hi) hi = v[k]; }
  });
  lo *= s.scale; hi *= s.scale;
  if (s.band) {            // a limit near the data is in view (the stroke ends), a far one not
    var span = Math.max(hi - lo, 1e-9), b0 = s.band[0] * s.scale, b1 = s.band[1] * s.scale;
    if (b0 > lo - span) lo = Math.min(lo, b0);
    if (b1 < hi + span) hi = Math.max(hi, b1);
  }
  if (!(hi - lo > 1e-9 * Math.max(1, Math.abs(hi)))) { lo -= 1; hi += 1; }
  var pad = (hi - lo) * 0.06;
  return [lo - pad, hi + pad];
};

KSS.Chart.prototype.draw = function (t0, t1, frame) {
  var s = fit(this.canvas), ctx = s[0], w = s[1], h = s[2];
  if (w <= PAD.left + PAD.right || h <= PAD.top + PAD.bottom) return;   // not laid out
  this.t0 = t0; this.t1 = t1;
  var key = [t0, t1, w, h, this.canvas.width].join(" ");
  if (key !== this.key) { this._background(t0, t1, w, h); this.key = key; }
  ctx.clearRect(0, 0, w, h);
  ctx.drawImage(this.cache, 0, 0, w, h);
  var x = PAD.left + (frame * this.dt - t0) / (t1 - t0) * (w - PAD.left - PAD.right);
  ctx.strokeStyle = "#1d2430";
  ctx.lineWidth = 1;
  ctx.beginPath(); ctx.moveTo(x, PAD.top); ctx.lineTo(x, h - PAD.bottom); ctx.stroke();
  var self = this;
  this.spec.traces.forEach(function (trace, i) {
    self.values[i].textContent = KSS.format(self.series[trace.series][frame] * self.spec.scale);
  });
};

function reuse(c, w, h) {   // the cache canvas at w x h css px, cleared, its context
  var ratio = window.devicePixelRatio || 1, cw = Math.round(w * ratio), ch = Math.round(h * ratio);
  if (c.width !== cw || c.height !== ch) { c.width = cw; c.height = ch; }
  var ctx = c.getContext("2d");
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  ctx.clearRect(0, 0, w, h);
  return ctx;
}

KSS.Chart.prototype._background = function (t0, t1, w, h) {
  var ctx = reuse(this.cache, w, h), s = this.spec, self = this;
  var pw = w - PAD.left - PAD.right, ph = h - PAD.top - PAD.bottom, r = this.range;
  var toY = function (v) { return PAD.top + (r[1] - v) / (r[1] - r[0]) * ph; };
  KSS.axes(ctx, t0, t1, r, w, h, toY);
  var k0 = Math.max(0, Math.floor(t0 / this.dt));
  var k1 = Math.min(this.series[s.traces[0].series].length - 1, Math.ceil(t1 / this.dt));
  var x0 = PAD.left + (k0 * this.dt - t0) / (t1 - t0) * pw;
  var width = Math.max(1, Math.round((k1 - k0) * this.dt / (t1 - t0) * pw));
  if (s.band) {
    ctx.setLineDash([5, 4]); ctx.strokeStyle = "#30343b"; ctx.lineWidth = 1;
    s.band.forEach(function (b) {
      var y = toY(b * s.scale);
      if (y >= PAD.top && y <= h - PAD.bottom) {
        ctx.beginPath(); ctx.moveTo(PAD.left, y); ctx.lineTo(w - PAD.right, y); ctx.stroke();
      }
    });
    ctx.setLineDash([]);
  }
  ctx.save();
  ctx.beginPath(); ctx.rect(PAD.left, PAD.top, pw, ph); ctx.clip();
  s.traces.forEach(function (trace, i) {
    ctx.strokeStyle = self.colour(trace, i);
    ctx.lineWidth = trace.role === "achieved" ? 1.6 : 1.2;
    ctx.setLineDash(trace.role === "achieved" ? [4, 3] : []);
    KSS.trace(ctx, self.series[trace.series], k0, k1, x0, width, toY, s.scale);
  });
  ctx.restore();
  ctx.setLineDash([]);
  var marked = KSS.marked(this.series, this.kinds, s.marks, k0, k1, width);
  ctx.fillStyle = KSS.OVER;
  for (var c = 0; c < width; c++) {
    if (marked[c]) ctx.fillRect(x0 + c, h - PAD.bottom - 4, 1.5, 4);
  }
};

KSS.axes = function (ctx, t0, t1, r, w, h, toY, pad) {
  var PAD = pad || PADDING, pw = w - PAD.left - PAD.right;
  ctx.fillStyle = "#fff"; ctx.fillRect(0, 0, w, h);
  ctx.font = "10px system-ui, sans-serif"; ctx.lineWidth = 1;
  KSS.ticks(r[0], r[1], 4).forEach(function (v) {
    var y = toY(v);
    ctx.strokeStyle = v === 0 ? "#b8bec8" : "#eceff3";
    ctx.beginPath(); ctx.moveTo(PAD.left, y); ctx.lineTo(w - PAD.right, y); ctx.stroke();
    ctx.fillStyle = "#6b7585"; ctx.textAlign = "right";
    ctx.fillText(KSS.format(v), PAD.left - 4, y + 3);
  });
  KSS.ticks(t0, t1, Math.max(2, Math.floor(pw / 90))).forEach(function (t) {
    var x = PAD.left + (t - t0) / (t1 - t0) * pw;
    ctx.strokeStyle = "#eceff3";
    ctx.beginPath(); ctx.moveTo(x, PAD.top); ctx.lineTo(x, h - PAD.bottom); ctx.stroke();
    ctx.fillStyle = "#6b7585"; ctx.textAlign = "center";
    ctx.fillText(KSS.format(t) + " s", x, h - 5);
  });
  ctx.textAlign = "left";
};

/* the whole flight: one row per limit kind, red where some leg or axis is over; the window */
KSS.Strip = function (canvas, series, limits, info, onseek) {
  this.canvas = canvas;
  this.series = series;
  this.limits = limits;
  this.dt = info.frame_s;
  this.frames = info.frames;
  this.span = Math.max(info.frames - 1, 1) * info.frame_s;     // as the charts' whole window
  this.cache = document.createElement("canvas");
  this.key = "";
  var self = this;
  KSS.seeker(canvas, function (x) {
    return (x - STRIP.left) / (canvas.clientWidth - STRIP.left - STRIP.right) * self.span;
  }, onseek);
};

KSS.Strip.prototype.draw = function (t0, t1, frame) {
  var s = fit(this.canvas), ctx = s[0], w = s[1], h = s[2], T = this.span;
  if (w <= STRIP.left + STRIP.right || h <= STRIP.top + STRIP.bottom) return;   // not laid out
  var pw = w - STRIP.left - STRIP.right, key = [w, h, this.canvas.width].join(" ");
  if (key !== this.key) { this._background(w, h); this.key = key; }
  ctx.clearRect(0, 0, w, h);
  ctx.drawImage(this.cache, 0, 0, w, h);
  ctx.fillStyle = "rgba(31,111,209,0.12)"; ctx.strokeStyle = "#1f6fd1";
  var a = STRIP.left + t0 / T * pw, b = STRIP.left + t1 / T * pw;
  ctx.fillRect(a, 2, Math.max(b - a, 1), h - STRIP.bottom - 2);
  var x = STRIP.left + frame * this.dt / T * pw;
  ctx.beginPath(); ctx.moveTo(x, 2); ctx.lineTo(x, h - STRIP.bottom); ctx.stroke();
};

KSS.Strip.prototype._background = function (w, h) {
  var ctx = reuse(this.cache, w, h), kinds = this.limits.kinds;
  var T = this.span, pw = w - STRIP.left - STRIP.right;
  KSS.axes(ctx, 0, T, [0, 1], w, h, function () { return -10; }, STRIP);
  var row = (h - STRIP.bottom - 4) / kinds.length, self = this;
  ctx.font = "9px system-ui, sans-serif";
  kinds.forEach(function (kind, i) {
    var y = 3 + i * row;
    ctx.fillStyle = "#6b7585"; ctx.textAlign = "right";
    ctx.fillText(kind, STRIP.left - 4, y + row - 1.5);
    var marked = KSS.marked(self.series, kinds, [[i, 63]], 0, self.frames - 1, Math.round(pw));
    ctx.fillStyle = KSS.OVER;
    for (var c2 = 0; c2 < marked.length; c2++) {
      if (marked[c2]) ctx.fillRect(STRIP.left + c2, y, 1.5, row - 1);
    }
  });
  ctx.textAlign = "left";
};

/* click or drag on `canvas`: onseek(time of the pointer's x, by `toTime`) */
KSS.seeker = function (canvas, toTime, onseek) {
  var down = false;
  function go(e) {
    var box = canvas.getBoundingClientRect();
    onseek(toTime(e.clientX - box.left));
  }
  canvas.addEventListener("pointerdown", function (e) {
    down = true; canvas.setPointerCapture(e.pointerId); go(e);
  });
  canvas.addEventListener("pointermove", function (e) { if (down) go(e); });
  canvas.addEventListener("pointerup", function () { down = false; });
};
})();
