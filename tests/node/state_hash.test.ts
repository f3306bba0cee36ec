/** The share token's place in the page's hash: read among other entries, written keeping them. */
import { describe, expect, it } from 'vitest';
import { readStateHash, writeStateHash } from '../../src/ui/state/stateHash';

describe('state hash', () => {
  it('reads the token among other entries and writes it back keeping them', () => {
    expect(readStateHash('')).toBeNull();
    expect(readStateHash('#s=1.AIAB-_')).toBe('1.AIAB-_');
    expect(readStateHash('#view=front&s=1.AB')).toBe('1.AB');
    expect(writeStateHash('', '1.AB-_')).toBe('#s=1.AB-_');
    expect(writeStateHash('#view=front&s=1.AB', '1.CD')).toBe('#view=front&s=1.CD');
    expect(writeStateHash('#view=front&s=1.AB', null)).toBe('#view=front');
    expect(writeStateHash('#s=1.AB', null)).toBe('');
  });
});
