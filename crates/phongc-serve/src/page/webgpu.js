// Draws a scene's draw list in WebGPU from phongc's WGSL, as a WebGPU host would: one
// bind group laid out from the manifest record's bindings (numbers and kinds), vertex
// buffers at the record's locations and formats, into an RGBA8 target with a 32-bit
// float depth buffer, read back as RGBA8 rows from the top. WebGPU takes flat varyings
// from the first vertex, as phongc's shaders expect: the triangles are drawn as given.
"use strict";

let gpuDevice = null;

async function webgpuDevice() {
  if (gpuDevice) return gpuDevice;
  if (!navigator.gpu) return null;
  const adapter = await navigator.gpu.requestAdapter();
  if (!adapter) return null;
  gpuDevice = await adapter.requestDevice();
  return gpuDevice;
}

function gpuBuffer(device, data, usage) {
  // Bindings need a size that is a multiple of 4, and at least 4.
  const size = Math.max(4, Math.ceil(data.byteLength / 4) * 4);
  const buffer = device.createBuffer({ size, usage: usage | GPUBufferUsage.COPY_DST });
  const padded = new Uint8Array(size);
  padded.set(data);
  device.queue.writeBuffer(buffer, 0, padded);
  return buffer;
}

function gpuTexture(device, t) {
  const srgb = t.encoding === "srgb";
  const [w, h] = [t.levels[0].width, t.levels[0].height];
  const texture = device.createTexture({
    size: [w, h],
    mipLevelCount: t.levels.length,
    format: srgb ? "rgba8unorm-srgb" : "rgba16float",
    usage: GPUTextureUsage.TEXTURE_BINDING | GPUTextureUsage.COPY_DST,
  });
  t.levels.forEach((level, i) => {
    device.queue.writeTexture(
      { texture, mipLevel: i },
      bytes(level.texels),
      { bytesPerRow: level.width * (srgb ? 4 : 8), rowsPerImage: level.height },
      [level.width, level.height],
    );
  });
  return texture;
}

const BINDING_LAYOUT = {
  uniform: () => ({ buffer: { type: "uniform" } }),
  storage: () => ({ buffer: { type: "read-only-storage" } }),
  sampler: () => ({ sampler: { type: "filtering" } }),
  texture: () => ({ texture: { sampleType: "float" } }),
};

async function drawSceneWebGPU(list) {
  const device = await webgpuDevice();
  if (!device) return null;
  device.pushErrorScope("validation");
  const [width, height] = [list.width, list.height];
  // An sRGB scene's image is stored encoded: the target encodes what the shaders write.
  const format = list.output === "srgb" ? "rgba8unorm-srgb" : "rgba8unorm";
  const target = device.createTexture({
    size: [width, height],
    format,
    usage: GPUTextureUsage.RENDER_ATTACHMENT | GPUTextureUsage.COPY_SRC,
  });
  const depth = device.createTexture({ size: [width, height], format: "depth32float", usage: GPUTextureUsage.RENDER_ATTACHMENT });
  const encoder = device.createCommandEncoder();
  const [r, g, b] = list.background;
  const pass = encoder.beginRenderPass({
    colorAttachments: [{ view: target.createView(), clearValue: { r, g, b, a: 1 }, loadOp: "clear", storeOp: "store" }],
    depthStencilAttachment: { view: depth.createView(), depthClearValue: 1, depthLoadOp: "clear", depthStoreOp: "store" },
  });
  for (const object of list.objects) {
    const record = object.record;
    const module = device.createShaderModule({ code: object.wgsl });
    const visibility = GPUShaderStage.VERTEX | GPUShaderStage.FRAGMENT;
    const bindings = record.bindings.filter((b) => BINDING_LAYOUT[b.kind]);
    const layout = device.createBindGroupLayout({
      entries: bindings.map((b) => ({ binding: b.binding, visibility, ...BINDING_LAYOUT[b.kind]() })),
    });
    const buffers = record.vertex_inputs.map((input) => ({
      arrayStride: 4 * COMPONENTS[input.format],
      attributes: [{ shaderLocation: input.location, offset: 0, format: input.format }],
    }));
    const blend = object.translucent
      ? { color: { srcFactor: "src-alpha", dstFactor: "one-minus-src-alpha" }, alpha: { srcFactor: "one", dstFactor: "one-minus-src-alpha" } }
      : undefined;
    const pipeline = device.createRenderPipeline({
      layout: device.createPipelineLayout({ bindGroupLayouts: [layout] }),
      vertex: { module, entryPoint: "vs_main", buffers },
      fragment: { module, entryPoint: "fs_main", targets: [{ format, blend }] },
      primitive: {
        topology: "triangle-list",
        frontFace: object.front_clockwise ? "cw" : "ccw",
        cullMode: object.cull_back ? "back" : "none",
      },
      depthStencil: { format: "depth32float", depthWriteEnabled: !object.translucent, depthCompare: "less" },
    });
    const entries = bindings.map((b) => {
      if (b.kind === "uniform") return { binding: b.binding, resource: { buffer: gpuBuffer(device, bytes(object.buffers[b.binding]), GPUBufferUsage.UNIFORM) } };
      if (b.kind === "storage") return { binding: b.binding, resource: { buffer: gpuBuffer(device, bytes(object.buffers[b.binding]), GPUBufferUsage.STORAGE) } };
      if (b.kind === "sampler") {
        const mode = object.samplers[b.binding] === "clamp" ? "clamp-to-edge" : "repeat";
        return {
          binding: b.binding,
          resource: device.createSampler({ addressModeU: mode, addressModeV: mode, magFilter: "linear", minFilter: "linear", mipmapFilter: "linear" }),
        };
      }
      return { binding: b.binding, resource: gpuTexture(device, object.textures[b.binding]).createView() };
    });
    pass.setPipeline(pipeline);
    pass.setBindGroup(0, device.createBindGroup({ layout, entries }));
    record.vertex_inputs.forEach((input, slot) => {
      pass.setVertexBuffer(slot, gpuBuffer(device, bytes(object.inputs[input.name]), GPUBufferUsage.VERTEX));
    });
    const indices = bytes(object.indices);
    pass.setIndexBuffer(gpuBuffer(device, indices, GPUBufferUsage.INDEX), "uint32");
    pass.drawIndexed(indices.byteLength / 4);
  }
  pass.end();
  const stride = Math.ceil((width * 4) / 256) * 256;
  const readback = device.createBuffer({ size: stride * height, usage: GPUBufferUsage.COPY_DST | GPUBufferUsage.MAP_READ });
  encoder.copyTextureToBuffer({ texture: target }, { buffer: readback, bytesPerRow: stride }, [width, height]);
  device.queue.submit([encoder.finish()]);
  const error = await device.popErrorScope();
  if (error) throw new Error(error.message);
  await readback.mapAsync(GPUMapMode.READ);
  const rows = new Uint8Array(readback.getMappedRange());
  const pixels = new Uint8Array(width * height * 4);
  for (let y = 0; y < height; y++) pixels.set(rows.subarray(y * stride, y * stride + width * 4), y * width * 4);
  readback.unmap();
  return pixels;
}
