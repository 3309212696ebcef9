/* kss747 view: the flight's data, as kss747/view/packing.py packs it (float32 series,
   byte-shuffled, deflated, base64), inflated by the browser's own DecompressionStream. */
(function () {
"use strict";
window.KSS = window.KSS || {};
var KSS = window.KSS;

KSS.ENCODING = "shuffle-deflate-base64";

KSS.readData = function () {
  return JSON.parse(document.getElementById("kss-data").textContent);
};

async function inflate(base64) {
  var text = atob(base64), deflated = new Uint8Array(text.length);
  for (var i = 0; i < text.length; i++) deflated[i] = text.charCodeAt(i);
  var stream = new Blob([deflated]).stream().pipeThrough(new DecompressionStream("deflate"));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}

/* the block's series as typed arrays of `Type` (its values `size` bytes, shuffled) */
async function unblock(block, frames, Type) {
  var raw = await inflate(block.data), size = Type.BYTES_PER_ELEMENT, n = block.names.length;
  if (raw.length !== n * frames * size) {
    throw new Error("series data holds " + raw.length + " bytes, not " + n * frames * size);
  }
  return block.names.map(function (name, c) {
    var bytes = new Uint8Array(frames * size);
    for (var b = 0; b < size; b++) {
      var plane = raw.subarray((c * size + b) * frames, (c * size + b + 1) * frames);
      for (var k = 0; k < frames; k++) bytes[k * size + b] = plane[k];
    }
    return new Type(bytes.buffer);
  });
}

/* {name: values}: float32 series as they are, words times their LSB (as kss747.variables) */
KSS.unpack = async function (packed) {
  if (packed.encoding !== KSS.ENCODING) {
    throw new Error("series encoded as " + packed.encoding + ", not " + KSS.ENCODING);
  }
  if (new Uint8Array(new Uint16Array([1]).buffer)[0] !== 1) {
    throw new Error("this browser's typed arrays are not little-endian");
  }
  var out = {}, frames = packed.frames;
  var floats = await unblock(packed.float32, frames, Float32Array);
  packed.float32.names.forEach(function (name, i) { out[name] = floats[i]; });
  var words = await unblock(packed.words, frames, Int16Array);
  packed.words.names.forEach(function (name, i) {
    var lsb = packed.words.lsb[i], w = words[i], si = new Float64Array(frames);
    for (var k = 0; k < frames; k++) si[k] = w[k] * lsb;
    out[name] = si;
  });
  return out;
};
})();
