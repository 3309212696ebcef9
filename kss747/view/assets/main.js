/* kss747 view: the page's wiring. One frame is shown at a time (the slider, play at a speed,
   the keys, a click on any time line); the 3-D base, every chart, the readout and the state
   element follow it. window.kssView is the page's interface for scripts and tests: seek(k),
   frame(), time(), legs() (the file's commanded legs at the frame), drawnLegs() (the lengths of
   the legs as drawn, from their joints), achievedLegs(), play(), pause(). */
(function () {
"use strict";
var KSS = window.KSS;

function el(id) { return document.getElementById(id); }
function text(tag, content, cls) {
  var node = document.createElement(tag);
  node.textContent = content;
  if (cls) node.className = cls;
  return node;
}
function column(series, names, k) {
  return names ? names.map(function (n) { return series[n][k]; }) : null;
}

/* the leg-length series `legNames` of the pose series `poseNames`, every frame */
KSS.addLegs = function (series, poseNames, legNames, g, frames) {
  var legs = legNames.map(function () { return new Float64Array(frames); });
  for (var k = 0; k < frames; k++) {
    KSS.legLengths(column(series, poseNames, k), g).forEach(function (l, i) { legs[i][k] = l; });
  }
  legNames.forEach(function (name, i) { series[name] = legs[i]; });
};

KSS.View = function (data, series) {
  var info = data.info;
  KSS.addLegs(series, data.pose, data.legs, data.geometry, info.frames);
  if (data.achieved_pose) {
    KSS.addLegs(series, data.achieved_pose, data.achieved_legs, data.geometry, info.frames);
  }
  this.data = data;
  this.series = series;
  this.frames = info.frames;
  this.dt = info.frame_s;
  this.span = Math.max(this.frames - 1, 1) * this.dt;
  this.frame = 0;
  this.playing = false;
  this.drawn = { main: null, ghost: null };
  var self = this, seek = function (t) { self.pause(); self.seek(Math.round(t / self.dt)); };
  this.scene = new KSS.Base3D(el("scene"), data.geometry);
  this.scene.onchange = function () { self.request(); };
  this.strip = new KSS.Strip(el("overview"), series, data.limits, info, seek);
  this.charts = [];
  data.charts.forEach(function (row) {
    var div = document.createElement("div");
    div.className = "row";
    div.style.setProperty("--n", row.length);
    el("charts").appendChild(div);
    row.forEach(function (spec) {
      self.charts.push(new KSS.Chart(div, spec, series, info, data.limits.kinds, seek));
    });
  });
  this._header(info, data.limits);
  this._controls(info);
  this._episodes(data.limits);
  el("ghost-box").hidden = !data.achieved_pose;
  window.addEventListener("resize", function () { self.request(); });
  this.render();
};

KSS.View.prototype._header = function (info, limits) {
  el("title").textContent = "kss747 view: " + info.scenario + " (" + info.file + ")";
  el("subtitle").textContent = info.frames.toLocaleString("en") + " frames x " +
    info.frame_s * 1000 + " ms = " + KSS.format(info.frames * info.frame_s) + " s; " +
    info.model + "; " + info.interpreter + " engine; " +
    (info.achieved ? "commanded and achieved motion" : "commanded motion (the file holds " +
     "no achieved motion)") + "; limits: " + (limits.violations ? limits.violations
     .toLocaleString("en") + " violation(s) in " + limits.frames_over.toLocaleString("en") +
     " frame(s)" : "none exceeded");
};

KSS.View.prototype._controls = function (info) {
  var self = this, slider = el("time");
  slider.max = String(this.frames - 1);
  slider.addEventListener("input", function () { self.pause(); self.seek(+slider.value); });
  el("play").addEventListener("click", function () { self.toggle(); });
  el("back").addEventListener("click", function () { self.pause(); self.seek(self.frame - 1); });
  el("forward").addEventListener("click", function () {
    self.pause(); self.seek(self.frame + 1);
  });
  el("speed").addEventListener("change", function () { self.clock = null; });
  var win = el("window");
  win.value = info.frames * info.frame_s <= 120 ? "0" : "60";
  win.addEventListener("change", function () { self.request(); });
  el("ghost").addEventListener("change", function () { self.request(); });
  document.querySelectorAll("#views button").forEach(function (b) {
    b.addEventListener("click", function () {
      self.scene.setView(b.dataset.view); self.request();
    });
  });
  document.addEventListener("keydown", function (e) {
    if (e.target === slider || e.target.tagName === "SELECT") return;
    var step = e.shiftKey ? Math.round(1 / self.dt) : 1;
    var go = { ArrowLeft: self.frame - step, ArrowRight: self.frame + step, Home: 0,
               End: self.frames - 1 }[e.key];
    if (e.key === " ") { e.preventDefault(); self.toggle(); }
    else if (go !== undefined) { e.preventDefault(); self.pause(); self.seek(go); }
  });
};

KSS.View.prototype._episodes = function (limits) {
  var self = this, list = el("episodes");
  el("limits-count").textContent = limits.violations
    ? limits.violations.toLocaleString("en") + " violation(s), " +
      limits.episodes_total.toLocaleString("en") + " episode(s)" +
      (limits.episodes_total > limits.episodes.length
        ? " (the first " + limits.episodes.length.toLocaleString("en") + " listed)" : "")
    : "none exceeded (stroke, leg speed, Table 1 axes)";
  limits.episodes.forEach(function (e) {
    var kind = limits.kinds[e[0]], item = limits.items[kind][e[1]];
    var when = KSS.format(e[2] * self.dt) + (e[3] > e[2] ? "-" + KSS.format(e[3] * self.dt) : "");
    var li = text("li", kind + " " + item + ": " + when + " s, peak " + e[4]);
    li.addEventListener("click", function () { self.pause(); self.seek(e[2]); });
    list.appendChild(li);
  });
};

KSS.View.prototype.seek = function (k) {
  this.frame = Math.max(0, Math.min(this.frames - 1, Math.round(k) || 0));
  this.render();
  return this.frame;
};

KSS.View.prototype.toggle = function () { if (this.playing) this.pause(); else this.play(); };

KSS.View.prototype.play = function () {
  if (this.frame >= this.frames - 1) this.frame = 0;
  this.playing = true;
  this.clock = null;
  el("play").innerHTML = "&#10074;&#10074;";
  var self = this;
  requestAnimationFrame(function tick(now) {
    if (!self.playing) return;
    if (self.clock === null) self.clock = [now, self.frame];
    var k = self.clock[1] + (now - self.clock[0]) / 1000 * +el("speed").value / self.dt;
    self.frame = Math.min(self.frames - 1, Math.floor(k));
    self.render();
    if (self.frame >= self.frames - 1) self.pause(); else requestAnimationFrame(tick);
  });
};

KSS.View.prototype.pause = function () {
  this.playing = false;
  el("play").innerHTML = "&#9654;";
};

KSS.View.prototype.request = function () {
  var self = this;
  if (this.pending) return;
  this.pending = true;
  requestAnimationFrame(function () { self.pending = false; self.render(); });
};

/* the charts' time window [t0, t1] s: the whole flight, or `window` s about the frame, its
   start a multiple of window / 1000 (about a pixel: the charts are redrawn when it moves) */
KSS.View.prototype.window = function () {
  var w = +el("window").value, t = this.frame * this.dt, q = w / 1000;
  if (!(w > 0) || w >= this.span) return [0, this.span];
  var t0 = Math.max(0, Math.min(this.span - w, Math.round((t - w / 2) / q) * q));
  return [t0, t0 + w];
};

KSS.View.prototype.render = function () {
  var d = this.data, k = this.frame, s = this.series;
  var commanded = column(s, d.pose, k), achieved = column(s, d.achieved_pose, k);
  var ghost = achieved && el("ghost").checked ? commanded : null;
  var drawn = this.scene.draw(achieved || commanded, ghost,
                              achieved ? "solid: achieved; dashed: commanded" : "commanded");
  this.drawn = achieved ? { main: drawn.ghost, achieved: drawn.main }
                        : { main: drawn.main, achieved: null };
  var w = this.window();
  this.strip.draw(w[0], w[1], k);
  this.charts.forEach(function (c) { c.draw(w[0], w[1], k); });
  el("time").value = String(k);
  el("clock").textContent = "t = " + (k * this.dt).toFixed(2) + " s / " +
    (this.span).toFixed(2) + " s (frame " + k + ")";
  this._readout(k, commanded, achieved);
  var state = el("state").dataset;
  state.frame = String(k);
  state.time = String(k * this.dt);
  state.legs = this.legs().join(",");
  state.drawnLegs = (this.drawn.main || []).join(",");
  state.achievedLegs = (this.achievedLegs() || []).join(",");
};

KSS.View.prototype.legs = function () { return column(this.series, this.data.legs, this.frame); };
KSS.View.prototype.achievedLegs = function () {
  return column(this.series, this.data.achieved_legs, this.frame);
};

KSS.View.prototype._readout = function (k, commanded, achieved) {
  var g = this.data.geometry, legs = this.legs(), alegs = this.achievedLegs();
  var table = document.createElement("table"), head = document.createElement("tr");
  ["leg", "length (m)", "stroke used"].concat(alegs ? ["achieved (m)", "used"] : [])
    .forEach(function (h) { head.appendChild(text("th", h)); });
  table.appendChild(head);
  legs.forEach(function (l, i) {
    var tr = document.createElement("tr"), name = text("td", "leg " + (i + 1));
    var swatch = text("span", "", "swatch");
    swatch.style.background = KSS.strokeColour(KSS.strokeUsed(l, i, g));
    name.prepend(swatch);
    tr.appendChild(name);
    tr.appendChild(text("td", l.toFixed(4)));
    var used = KSS.strokeUsed(l, i, g);
    tr.appendChild(text("td", (100 * used).toFixed(1) + " %", used > 1 ? "now-over" : ""));
    if (alegs) {
      var ua = KSS.strokeUsed(alegs[i], i, g);
      tr.appendChild(text("td", alegs[i].toFixed(4)));
      tr.appendChild(text("td", (100 * ua).toFixed(1) + " %", ua > 1 ? "now-over" : ""));
    }
    table.appendChild(tr);
  });
  var names = ["x (m)", "y (m)", "z (m)", "psi (deg)", "theta (deg)", "phi (deg)"];
  var pose = function (p) {
    return p.map(function (v, i) { return (i < 3 ? v : v * 180 / Math.PI).toFixed(3); });
  };
  var poses = document.createElement("table"), row = document.createElement("tr");
  row.appendChild(text("th", "pose"));
  names.forEach(function (n) { row.appendChild(text("th", n)); });
  poses.appendChild(row);
  [["commanded", commanded], ["achieved", achieved]].forEach(function (p) {
    if (!p[1]) return;
    var tr = document.createElement("tr");
    tr.appendChild(text("td", p[0]));
    pose(p[1]).forEach(function (v) { tr.appendChild(text("td", v)); });
    poses.appendChild(tr);
  });
  var lim = this.data.limits, over = [], s = this.series;
  lim.kinds.forEach(function (kind) {
    var bits = s["limit_" + kind][k];
    lim.items[kind].forEach(function (item, i) {
      if (bits & (1 << i)) over.push(kind + " " + item);
    });
  });
  var now = text("p", over.length ? "over now: " + over.join(", ") : "no limit exceeded now",
                 over.length ? "now-over" : "");
  el("readout").replaceChildren(table, poses, now);
};

KSS.boot = async function () {
  try {
    var data = KSS.readData();
    var view = new KSS.View(data, await KSS.unpack(data.series));
    window.kssView = {
      frames: view.frames,
      seek: function (k) { return view.seek(k); },
      frame: function () { return view.frame; },
      time: function () { return view.frame * view.dt; },
      legs: function () { return view.legs(); },
      drawnLegs: function () { return view.drawn.main; },
      achievedLegs: function () { return view.achievedLegs(); },
      drawnAchievedLegs: function () { return view.drawn.achieved; },
      play: function () { view.play(); },
      pause: function () { view.pause(); },
      playing: function () { return view.playing; }
    };
    document.body.dataset.ready = "yes";
  } catch (err) {
    el("subtitle").replaceChildren(text("span", "cannot show this flight: " + err.message,
                                        "error"));
    document.body.dataset.error = String(err.message);
    throw err;
  }
};

KSS.boot();
})();
