import type { BufferAttribute, WebGPURenderer } from 'three/webgpu';

interface AttributeData {
  buffer?: GPUBuffer;
}

interface DataBackend {
  isWebGPUBackend?: boolean;
  device?: GPUDevice;
  get(object: object): AttributeData;
}

/**
 * Makes three.js draw `attribute` straight from `buffer`, a GPU buffer our compute passes write, so
 * posed vertices never travel back to the CPU. three.js's WebGPU backend creates an attribute's
 * buffer only where none is recorded for it, so recording ours first is enough. Ownership passes to
 * three.js: disposing the geometry destroys `buffer`. Never bump `attribute.version`, or three.js
 * would upload `attribute.array` over the computed data.
 *
 * @param renderer an initialised `WebGPURenderer` with the WebGPU backend, on the buffer's device
 * @param attribute the geometry attribute; its `count` sets how many vertices are drawn
 * @param buffer `[count, itemSize]` tightly packed 32-bit values, with `VERTEX` usage
 */
export function bindVertexBuffer(renderer: WebGPURenderer, attribute: BufferAttribute, buffer: GPUBuffer): void {
  const backend = renderer.backend as unknown as DataBackend;
  if (!backend.isWebGPUBackend) throw new Error('bindVertexBuffer needs the WebGPU backend of WebGPURenderer');
  if ((buffer.usage & GPUBufferUsage.VERTEX) === 0) throw new Error('bindVertexBuffer: the buffer lacks VERTEX usage');
  if (buffer.size < attribute.count * attribute.itemSize * 4) {
    throw new Error(
      `bindVertexBuffer: ${buffer.size} bytes cannot hold ${attribute.count}×${attribute.itemSize} floats`,
    );
  }
  const data = backend.get(attribute);
  if (data.buffer !== undefined && data.buffer !== buffer) {
    throw new Error('bindVertexBuffer: three.js has already uploaded this attribute; bind before the first render');
  }
  data.buffer = buffer;
}
