/* kss747 view: the motion base in 3-D, drawn by hand on a 2-D canvas (perspective projection).
   Frames as kss747.platform has them: O_e x forward, y right, z down (up is -z), origin at the
   neutral centroid; a pose [x, y, z, psi, theta, phi] puts platform joint q at p + R q with
   R = Rz(psi) Ry(theta) Rx(phi); leg i runs from base joint i to platform joint i. */
(function () {
"use strict";
var KSS = window.KSS;

KSS.rotation = function (psi, theta, phi) {
  var cp = Math.cos(psi), sp = Math.sin(psi), ct = Math.cos(theta), st = Math.sin(theta);
  var cf = Math.cos(phi), sf = Math.sin(phi);
  return [[cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf],
          [sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf],
          [-st, ct * sf, ct * cf]];
};

KSS.apply = function (pose, r, q) {   // p + R q
  return [pose[0] + r[0][0] * q[0] + r[0][1] * q[1] + r[0][2] * q[2],
          pose[1] + r[1][0] * q[0] + r[1][1] * q[1] + r[1][2] * q[2],
          pose[2] + r[2][0] * q[0] + r[2][1] * q[1] + r[2][2] * q[2]];
};

/* (6) leg lengths of `pose` on the base `g` (O_e: base joints g.base, platform joints
   g.platform): |p + R q_i - b_i| */
KSS.legLengths = function (pose, g) {
  var r = KSS.rotation(pose[3], pose[4], pose[5]);
  return g.platform.map(function (q, i) {
    var p = KSS.apply(pose, r, q), b = g.base[i];
    return Math.hypot(p[0] - b[0], p[1] - b[1], p[2] - b[2]);
  });
};

KSS.strokeUsed = function (length, i, g) {
  // share of the way from the neutral length to the stroke end the leg heads for (1: at it)
  var n = g.neutral[i];
  return length >= n ? (length - n) / (g.leg_max - n) : (n - length) / (n - g.leg_min);
};

KSS.strokeColour = function (used) {
  if (!(used <= 1)) return "#7a0a55";
  var u = Math.max(0, used);
  var hue = u < 0.5 ? 130 - 140 * u : 60 - 120 * (u - 0.5);
  return "hsl(" + hue.toFixed(0) + " " + (70 + 15 * u).toFixed(0) + "% " +
         (40 + 7 * u).toFixed(0) + "%)";
};

KSS.VIEWS = { iso: [210, 24], side: [90, 0], rear: [180, 0], top: [180, 89.9] };

KSS.Base3D = function (canvas, geometry) {
  this.canvas = canvas;
  this.g = geometry;
  this.baseRing = ring(geometry.base);            // the joints in angular order, each ring
  this.topRing = ring(geometry.platform);
  this.dist = 10;
  this.floor = geometry.base[0][2];           // the base joints' plane (z down: below)
  this.target = [0, 0, this.floor / 2];
  this.setView("iso");
  this._pointer(canvas);
};

KSS.Base3D.prototype.setView = function (name) {
  this.az = KSS.VIEWS[name][0] * Math.PI / 180;
  this.el = KSS.VIEWS[name][1] * Math.PI / 180;
};

KSS.Base3D.prototype._pointer = function (canvas) {
  var self = this, last = null;
  canvas.addEventListener("pointerdown", function (e) {
    last = [e.clientX, e.clientY];
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener("pointermove", function (e) {
    if (!last) return;
    self.az -= (e.clientX - last[0]) * 0.01;
    self.el = Math.max(-0.2, Math.min(1.569, self.el + (e.clientY - last[1]) * 0.01));
    last = [e.clientX, e.clientY];
    if (self.onchange) self.onchange();
  });
  canvas.addEventListener("pointerup", function () { last = null; });
  canvas.addEventListener("wheel", function (e) {
    e.preventDefault();
    self.dist = Math.max(3, Math.min(40, self.dist * (e.deltaY > 0 ? 1.1 : 1 / 1.1)));
    if (self.onchange) self.onchange();
  }, { passive: false });
};

KSS.Base3D.prototype._camera = function (w, h) {
  var ce = Math.cos(this.el), t = this.target;
  var eye = [t[0] + this.dist * ce * Math.cos(this.az), t[1] + this.dist * ce * Math.sin(this.az),
             t[2] - this.dist * Math.sin(this.el)];
  var f = norm(sub(t, eye));
  var r = norm(cross(f, [0, 0, -1]));
  var u = cross(r, f);
  var fl = Math.min(w, h) * 1.9;
  return function (p) {
    var d = sub(p, eye);
    var z = Math.max(dot(d, f), 0.05);
    return [w / 2 + fl * dot(d, r) / z, h / 2 - fl * dot(d, u) / z];
  };
};

KSS.Base3D.prototype._size = function () {
  var c = this.canvas, ratio = window.devicePixelRatio || 1;
  var w = c.clientWidth, h = c.clientHeight;
  if (c.width !== Math.round(w * ratio) || c.height !== Math.round(h * ratio)) {
    c.width = Math.round(w * ratio);
    c.height = Math.round(h * ratio);
  }
  var ctx = c.getContext("2d");
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  return [ctx, w, h];
};

/* Draw the base at `pose` (solid, legs coloured by stroke used) and, if given, `ghost` (dashed);
   return the lengths of the legs drawn, {main: [6], ghost: [6] | null}, from their joints. */
KSS.Base3D.prototype.draw = function (pose, ghost, labels) {
  var s = this._size(), ctx = s[0], w = s[1], h = s[2];
  var project = this._camera(w, h), g = this.g, self = this;
  ctx.clearRect(0, 0, w, h);
  this._floor(ctx, project);
  this._axes(ctx, project, [0, 0, this.floor], [[1, 0, 0], [0, 1, 0], [0, 0, 1]], 0.9,
             ["x", "y", "z"], "base");
  var main = pose ? this._legs(pose) : null, shadow = ghost ? this._legs(ghost) : null;
  polygon(ctx, pick(g.base, this.baseRing).map(project), "rgba(120,130,145,0.18)", "#5d6675",
          []);
  if (shadow) {
    shadow.top.forEach(function (top, i) {
      line(ctx, project(g.base[i]), project(top), "rgba(60,60,60,0.55)", 1.2, [5, 4]);
    });
    polygon(ctx, pick(shadow.top, this.topRing).map(project), null, "rgba(40,40,40,0.7)",
            [5, 4]);
  }
  if (main) {
    var order = [0, 1, 2, 3, 4, 5].sort(function (a, b) { return main.used[a] - main.used[b]; });
    order.forEach(function (i) {             // the leg nearest its stroke end drawn last
      var over = !(main.used[i] <= 1);
      line(ctx, project(g.base[i]), project(main.top[i]), KSS.strokeColour(main.used[i]),
           over ? 6 : 4, []);
    });
    polygon(ctx, pick(main.top, this.topRing).map(project), "rgba(31,111,209,0.22)",
            "#1f5fb0", []);
    var r = KSS.rotation(pose[3], pose[4], pose[5]);
    this._axes(ctx, project, pose.slice(0, 3), [[r[0][0], r[1][0], r[2][0]],
               [r[0][1], r[1][1], r[2][1]], [r[0][2], r[1][2], r[2][2]]], 0.8,
               ["xc", "yc", "zc"], "cab");
    ctx.font = "11px system-ui, sans-serif";
    ctx.fillStyle = "#1d2430";
    main.top.forEach(function (top, i) {
      var p = project(self._outward(top, pose));
      ctx.fillText(String(i + 1), p[0] - 3, p[1] + 4);
    });
  }
  if (labels) {
    ctx.font = "11px system-ui, sans-serif";
    ctx.fillStyle = "#6b7585";
    ctx.fillText(labels, 8, h - 8);
  }
  return { main: main ? main.lengths : null, ghost: shadow ? shadow.lengths : null };
};

KSS.Base3D.prototype._legs = function (pose) {
  var g = this.g, r = KSS.rotation(pose[3], pose[4], pose[5]);
  var top = g.platform.map(function (q) { return KSS.apply(pose, r, q); });
  var lengths = top.map(function (p, i) { return Math.hypot(p[0] - g.base[i][0],
    p[1] - g.base[i][1], p[2] - g.base[i][2]); });
  return { top: top, lengths: lengths,
           used: lengths.map(function (l, i) { return KSS.strokeUsed(l, i, g); }) };
};

KSS.Base3D.prototype._outward = function (top, pose) {
  return [pose[0] + 1.18 * (top[0] - pose[0]), pose[1] + 1.18 * (top[1] - pose[1]),
          top[2] - 0.08];
};

KSS.Base3D.prototype._floor = function (ctx, project) {
  for (var k = -4; k <= 4; k++) {
    line(ctx, project([k, -4, this.floor]), project([k, 4, this.floor]), "#e6e9ee", 1, []);
    line(ctx, project([-4, k, this.floor]), project([4, k, this.floor]), "#e6e9ee", 1, []);
  }
};

KSS.Base3D.prototype._axes = function (ctx, project, origin, axes, size, names, title) {
  var colours = ["#d0202a", "#169c52", "#1f6fd1"], o = project(origin);
  ctx.font = "11px system-ui, sans-serif";
  axes.forEach(function (a, k) {
    var end = project([origin[0] + size * a[0], origin[1] + size * a[1],
                       origin[2] + size * a[2]]);
    line(ctx, o, end, colours[k], 2, k === 2 ? [3, 3] : []);
    ctx.fillStyle = colours[k];
    ctx.fillText(names[k], end[0] + 3, end[1] - 2);
  });
  ctx.fillStyle = "#6b7585";
  ctx.fillText(title, o[0] + 4, o[1] + 12);
};

function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
function cross(a, b) {
  return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
}
function norm(a) { var n = Math.hypot(a[0], a[1], a[2]); return [a[0] / n, a[1] / n, a[2] / n]; }

function line(ctx, a, b, colour, width, dash) {
  ctx.beginPath();
  ctx.setLineDash(dash);
  ctx.strokeStyle = colour;
  ctx.lineWidth = width;
  ctx.lineCap = "round";
  ctx.moveTo(a[0], a[1]);
  ctx.lineTo(b[0], b[1]);
  ctx.stroke();
  ctx.setLineDash([]);
}

function ring(joints) {   // indices of the joints in angular order about their centre (x-y)
  var cx = 0, cy = 0;
  joints.forEach(function (p) { cx += p[0] / joints.length; cy += p[1] / joints.length; });
  return joints.map(function (p, i) { return [Math.atan2(p[1] - cy, p[0] - cx), i]; })
    .sort(function (a, b) { return a[0] - b[0]; }).map(function (a) { return a[1]; });
}

function pick(points, order) { return order.map(function (i) { return points[i]; }); }

function polygon(ctx, points, fill, stroke, dash) {   // points in ring order, closed
  ctx.beginPath();
  ctx.setLineDash(dash);
  points.forEach(function (p, i) { if (i) ctx.lineTo(p[0], p[1]); else ctx.moveTo(p[0], p[1]); });
  ctx.closePath();
  if (fill) { ctx.fillStyle = fill; ctx.fill(); }
  ctx.strokeStyle = stroke;
  ctx.lineWidth = 1.5;
  ctx.stroke();
  ctx.setLineDash([]);
}
})();
