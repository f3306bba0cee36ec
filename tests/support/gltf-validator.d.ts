// Types for the parts of gltf-validator 2.0.0-dev.3.10 (no types of its own) that the tests use.
declare module 'gltf-validator' {
  /** One issue the validator found. */
  interface ValidationMessage {
    code: string;
    message: string;
    severity: number;
    pointer?: string;
  }
  /** The validator's report. */
  interface ValidationReport {
    issues: {
      numErrors: number;
      numWarnings: number;
      numInfos: number;
      numHints: number;
      messages: ValidationMessage[];
      truncated: boolean;
    };
  }
  /** Validates a GLB or glTF file's bytes. */
  function validateBytes(
    data: Uint8Array,
    options?: { maxIssues?: number; format?: 'gltf' | 'glb' },
  ): Promise<ValidationReport>;
  const validator: { validateBytes: typeof validateBytes };
  export default validator;
}
