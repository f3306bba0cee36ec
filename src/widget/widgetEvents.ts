/** `detail` of the `progress` event: bytes of the model read so far and their total. */
export interface AtlasBodyProgress {
  /** Bytes read. */
  loaded: number;
  /** Bytes the model's files hold (`model.json`'s sizes). */
  total: number;
}

/** `detail` of the `error` event. */
export interface AtlasBodyErrorDetail {
  /** What went wrong, as shown in the widget. */
  message: string;
  /** The error thrown. */
  error: unknown;
}
