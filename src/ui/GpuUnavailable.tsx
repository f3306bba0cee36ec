/** Props of {@link GpuUnavailable}. */
export interface GpuUnavailableProps {
  /** Why WebGPU could not start, in words, with the browsers or flags that provide it. */
  message: string;
}

/**
 * The notice shown where WebGPU cannot start: why, which browsers or flags give it, and that the body
 * is drawn by the slower CPU + WebGL fallback meanwhile.
 */
export function GpuUnavailable({ message }: GpuUnavailableProps) {
  return (
    <div className="notice" role="alert" data-testid="gpu-unavailable">
      <strong>ATLAS Web cannot start WebGPU.</strong>
      <p>{message}</p>
      <p>
        The body below is evaluated on the CPU and drawn with WebGL 2 instead: everything works, more slowly at the
        higher levels of detail.
      </p>
    </div>
  );
}
