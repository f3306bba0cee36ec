/** Props of {@link GpuUnavailable}. */
export interface GpuUnavailableProps {
  /** Why WebGPU could not start, in words, with the browsers or flags that provide it. */
  message: string;
}

/** The page shown instead of a canvas where WebGPU cannot start. */
export function GpuUnavailable({ message }: GpuUnavailableProps) {
  return (
    <div className="notice" role="alert" data-testid="gpu-unavailable">
      <strong>ATLAS Web cannot start WebGPU.</strong>
      <p>{message}</p>
    </div>
  );
}
