// Draws a scene's draw list (POST /api/draw) in WebGL2 from phongc's own GLSL ES 3.00,
// as a WebGL2 host would: every attribute, uniform block and texture found by the names
// in the object's manifest record, flat shaders' triangles reordered as the record's
// `provoking_vertex` asks (WebGL2 takes the last vertex and cannot be told otherwise).
"use strict";

const bytes = (b64) => Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));

function compile(gl, kind, source) {
  const shader = gl.createShader(kind);
  gl.shaderSource(shader, source);
  gl.compileShader(shader);
  if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(shader));
  return shader;
}

function link(gl, object) {
  const program = gl.createProgram();
  gl.attachShader(program, compile(gl, gl.VERTEX_SHADER, object.vertex));
  gl.attachShader(program, compile(gl, gl.FRAGMENT_SHADER, object.fragment));
  gl.linkProgram(program);
  if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(program));
  return program;
}

const COMPONENTS = { float32x2: 2, float32x3: 3, float32x4: 4 };

function texture(gl, t) {
  const name = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, name);
  const srgb = t.encoding === "srgb";
  t.levels.forEach((level, i) => {
    const data = bytes(level.texels);
    if (srgb) {
      gl.texImage2D(gl.TEXTURE_2D, i, gl.SRGB8_ALPHA8, level.width, level.height, 0, gl.RGBA, gl.UNSIGNED_BYTE, data);
    } else {
      gl.texImage2D(gl.TEXTURE_2D, i, gl.RGBA16F, level.width, level.height, 0, gl.RGBA, gl.HALF_FLOAT, new Uint16Array(data.buffer));
    }
  });
  const wrap = t.addressing === "clamp" ? gl.CLAMP_TO_EDGE : gl.REPEAT;
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, wrap);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, wrap);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR_MIPMAP_LINEAR);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAX_LEVEL, t.levels.length - 1);
  return name;
}

function drawObject(gl, object, options) {
  const record = object.record;
  const program = link(gl, object);
  gl.useProgram(program);
  const vao = gl.createVertexArray();
  gl.bindVertexArray(vao);
  for (const input of record.vertex_inputs) {
    const location = gl.getAttribLocation(program, input.glsl_name);
    if (location < 0) continue; // declared but optimised out of the linked program
    const buffer = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
    gl.bufferData(gl.ARRAY_BUFFER, bytes(object.inputs[input.name]), gl.STATIC_DRAW);
    gl.enableVertexAttribArray(location);
    gl.vertexAttribPointer(location, COMPONENTS[input.format], gl.FLOAT, false, 0, 0);
  }
  let indices = new Uint32Array(bytes(object.indices).buffer);
  if (record.provoking_vertex === "first" && options.honourProvokingVertex) {
    // WebGL2 takes flat varyings from a triangle's last vertex: (a, b, c) drawn as
    // (b, c, a) has the same winding and ends with a.
    const reordered = new Uint32Array(indices.length);
    for (let t = 0; t < indices.length; t += 3) {
      reordered[t] = indices[t + 1];
      reordered[t + 1] = indices[t + 2];
      reordered[t + 2] = indices[t];
    }
    indices = reordered;
  }
  const indexBuffer = gl.createBuffer();
  gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, indexBuffer);
  gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, indices, gl.STATIC_DRAW);
  let unit = 0;
  for (const binding of record.bindings) {
    const stages = [binding.glsl.vertex, binding.glsl.fragment].filter((n) => n);
    // A uniform block; a dynamic shader's light records are one too in GLSL (the
    // record says `storage` for the other targets, and gives the block's GLSL names).
    if (binding.kind !== "texture" && stages.length && object.uniforms[binding.binding] !== undefined) {
      const buffer = gl.createBuffer();
      gl.bindBuffer(gl.UNIFORM_BUFFER, buffer);
      gl.bufferData(gl.UNIFORM_BUFFER, bytes(object.uniforms[binding.binding]), gl.STATIC_DRAW);
      gl.bindBufferBase(gl.UNIFORM_BUFFER, binding.binding, buffer);
      for (const block of stages) {
        const index = gl.getUniformBlockIndex(program, block);
        if (index !== gl.INVALID_INDEX) gl.uniformBlockBinding(program, index, binding.binding);
      }
    } else if (binding.kind === "texture") {
      gl.activeTexture(gl.TEXTURE0 + unit);
      texture(gl, object.textures[binding.binding]);
      for (const name of stages) {
        const location = gl.getUniformLocation(program, name);
        if (location) gl.uniform1i(location, unit);
      }
      unit += 1;
    }
  }
  if (object.cull_back) gl.enable(gl.CULL_FACE); else gl.disable(gl.CULL_FACE);
  gl.cullFace(gl.BACK);
  gl.frontFace(object.front_clockwise ? gl.CW : gl.CCW);
  if (object.translucent) {
    gl.enable(gl.BLEND);
    gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
    gl.depthMask(false);
  } else {
    gl.disable(gl.BLEND);
    gl.depthMask(true);
  }
  gl.drawElements(gl.TRIANGLES, indices.length, gl.UNSIGNED_INT, 0);
}

// Draws `list` into `canvas`; returns its RGBA8 rows from the top. An sRGB scene
// (`list.output`) is drawn into an SRGB8_ALPHA8 framebuffer, which encodes what the
// shaders write (WebGL2's own framebuffer cannot), and its stored bytes are shown.
function drawScene(canvas, list, options) {
  canvas.width = list.width;
  canvas.height = list.height;
  const gl = canvas.getContext("webgl2", { antialias: false, preserveDrawingBuffer: true, premultipliedAlpha: false });
  if (!gl) throw new Error("this browser has no WebGL2");
  const srgb = list.output === "srgb";
  let target = null;
  if (srgb) {
    target = gl.createFramebuffer();
    gl.bindFramebuffer(gl.FRAMEBUFFER, target);
    for (const [attachment, format] of [[gl.COLOR_ATTACHMENT0, gl.SRGB8_ALPHA8], [gl.DEPTH_ATTACHMENT, gl.DEPTH_COMPONENT24]]) {
      const buffer = gl.createRenderbuffer();
      gl.bindRenderbuffer(gl.RENDERBUFFER, buffer);
      gl.renderbufferStorage(gl.RENDERBUFFER, format, list.width, list.height);
      gl.framebufferRenderbuffer(gl.FRAMEBUFFER, attachment, gl.RENDERBUFFER, buffer);
    }
    if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE) throw new Error("no SRGB8_ALPHA8 framebuffer");
  }
  gl.viewport(0, 0, list.width, list.height);
  const [r, g, b] = list.background;
  gl.clearColor(r, g, b, 1);
  gl.clearDepth(1);
  gl.depthMask(true);
  gl.enable(gl.DEPTH_TEST);
  gl.depthFunc(gl.LESS);
  gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
  for (const object of list.objects) drawObject(gl, object, options);
  const error = gl.getError();
  if (error !== gl.NO_ERROR) throw new Error("WebGL error 0x" + error.toString(16));
  const rows = new Uint8Array(list.width * list.height * 4);
  gl.readPixels(0, 0, list.width, list.height, gl.RGBA, gl.UNSIGNED_BYTE, rows);
  if (srgb) showStored(gl, rows, list.width, list.height);
  const stride = list.width * 4;
  const top = new Uint8Array(rows.length);
  for (let y = 0; y < list.height; y++) {
    top.set(rows.subarray((list.height - 1 - y) * stride, (list.height - y) * stride), y * stride);
  }
  return top;
}

// Shows `rows` (bottom row first, as read) on the canvas as they are: through a plain
// RGBA8 texture, since a blit from an sRGB buffer would decode them.
function showStored(gl, rows, width, height) {
  const stored = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, stored);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, width, height, 0, gl.RGBA, gl.UNSIGNED_BYTE, rows);
  const read = gl.createFramebuffer();
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, read);
  gl.framebufferTexture2D(gl.READ_FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, stored, 0);
  gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, null);
  gl.blitFramebuffer(0, 0, width, height, 0, 0, width, height, gl.COLOR_BUFFER_BIT, gl.NEAREST);
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
}

function toBase64(array) {
  let text = "";
  for (let i = 0; i < array.length; i += 0x8000) text += String.fromCharCode.apply(null, array.subarray(i, i + 0x8000));
  return btoa(text);
}
