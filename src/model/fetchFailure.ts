/**
 * Why a `fetch` of `url` threw (network error, blocked by CORS, refused), in words for the page: a
 * browser reports all of these as one `TypeError`, so a request to another origin names CORS as the
 * likely cause.
 * @param url what was fetched
 * @param error what `fetch` threw
 */
export function describeFetchFailure(url: URL, error: unknown): Error {
  const why = error instanceof Error ? error.message : String(error);
  const here = globalThis.location?.origin;
  if (here && url.origin !== here) {
    return new Error(
      `${url.origin} did not answer, or does not allow pages of ${here} to read its files (CORS headers ` +
        `missing): ${why}`,
    );
  }
  return new Error(`the request failed (${why})`);
}
