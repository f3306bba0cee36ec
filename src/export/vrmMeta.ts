/** One entry of model.json's `provenance.sources`: where a part of the model's data comes from. */
interface Source {
  what?: unknown;
  origin?: unknown;
  license?: unknown;
}

const CC0 = 'https://creativecommons.org/publicdomain/zero/1.0/';

/**
 * VRM 1.0 `meta` for an exported body, filled from the model's own provenance (model.json
 * `provenance`): the authors are the sources whose data the mesh carries under CC0, the copyright line
 * names them, the other sources' terms go to `thirdPartyLicenses`. When the model's license says CC0,
 * `otherLicenseUrl` is CC0 1.0 and the VRM license's settings forbid nothing, as CC0 does not; else
 * they are left out, which the VRM spec reads as its restrictive defaults.
 * @param name the model's name
 * @param provenance model.json's `provenance` object (unknown fields are ignored)
 */
export function vrmMeta(name: string, provenance: Record<string, unknown>): Record<string, unknown> {
  const sources = (Array.isArray(provenance.sources) ? provenance.sources : []) as Source[];
  const text = (v: unknown) => (typeof v === 'string' ? v : '');
  const cc0 = sources.filter((s) => text(s.license) === 'CC0-1.0' && text(s.origin));
  const others = sources.filter((s) => text(s.license) !== 'CC0-1.0' && text(s.origin));
  const license = text(provenance.license);
  const isCc0 = /CC0/.test(license);
  return {
    name: `ATLAS Web body (${name})`,
    version: '1',
    authors: ['ATLAS Web export (the body as its user made it)', ...cc0.map((s) => text(s.origin))],
    copyrightInformation: [license, ...cc0.map((s) => `${text(s.what)}: ${text(s.origin)}, ${text(s.license)}`)]
      .filter(Boolean)
      .join('\n'),
    ...(others.length
      ? { thirdPartyLicenses: others.map((s) => `${text(s.what)}: ${text(s.origin)} (${text(s.license)})`).join('\n') }
      : {}),
    licenseUrl: 'https://vrm.dev/licenses/1.0/',
    ...(isCc0
      ? {
          otherLicenseUrl: CC0,
          avatarPermission: 'everyone',
          allowExcessivelyViolentUsage: true,
          // CC0 forbids nothing, but these two are the avatar's own terms of use, which its user (the
          // author of the body) sets; the export keeps the conservative answers until they choose.
          allowExcessivelySexualUsage: false,
          commercialUsage: 'corporation',
          allowPoliticalOrReligiousUsage: true,
          allowAntisocialOrHateUsage: false,
          creditNotation: 'unnecessary',
          allowRedistribution: true,
          modification: 'allowModificationRedistribution',
        }
      : {}),
  };
}
