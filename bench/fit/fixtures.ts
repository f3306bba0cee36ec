/**
 * The renders committed under `tests/fixtures/fit-renders/` (360×480, seeds 900–903, held out from the
 * doc set's 1000–1099): what `npm test` fits end to end and what the bench suite `fit` times in Chromium.
 */
export const FIT_RENDER_FIXTURES = ['render-900', 'render-901', 'render-902', 'render-903'] as const;
