/** Why a photo could not be used; each code has its own message for the user. */
export type PhotoErrorCode = 'empty' | 'not-an-image' | 'unreadable' | 'too-small';

/** A photo the fitter cannot use, with a message that says why and what would work. */
export class PhotoError extends Error {
  /** What went wrong, for the UI to pick its help text. */
  readonly code: PhotoErrorCode;

  /**
   * @param code what went wrong
   * @param message the user-facing explanation
   */
  constructor(code: PhotoErrorCode, message: string) {
    super(message);
    this.name = 'PhotoError';
    this.code = code;
  }
}
