import { float, mix, texture, uniform, vec3 } from 'three/tsl';
import { Color, MeshPhysicalNodeMaterial, type Texture, TextureLoader, Vector3 } from 'three/webgpu';

/**
 * MakeHuman/MPFB skin regions with a mask in `public/assets/skin/`; `mouth` is the inside of the mouth
 * (the pocket of base-mesh faces that closes it, seen when the jaw opens).
 */
export const SKIN_REGIONS = [
  'lips',
  'fingernails',
  'toenails',
  'aureolae',
  'eyelids',
  'ears',
  'face',
  'mouth',
] as const;

/** A region's mask texture, by name. */
export type SkinMasks = Record<(typeof SKIN_REGIONS)[number], Texture>;

/** Options of {@link createSkinMaterial}. */
export interface SkinMaterialOptions {
  /** Base skin colour (sRGB). */
  tone?: Color;
  /** Region masks; without them the skin is one colour. */
  masks?: SkinMasks;
}

/** A skin material and the way to change its tone live. */
export interface SkinMaterial {
  /** The material to give a `BodyMesh`. */
  material: MeshPhysicalNodeMaterial;
  /** Changes the base skin colour (sRGB) without rebuilding the shader. */
  setTone(color: Color): void;
}

/**
 * The inside of the mouth: linear albedo, and the share of ambient light and of specular reflection it
 * keeps. The viewer casts no shadows, so without these the cavity would be lit like the cheek; they
 * stand in for the light the lips and cheeks would block.
 */
export const MOUTH_INTERIOR = { albedo: new Color(0.045, 0.012, 0.012), ambient: 0.15, specular: 0.25 };

const SHEEN = { amount: 0.35, roughness: 0.6, color: new Color(0xffd7c4) };
const CLEARCOAT = 0.1;

/**
 * A skin shader in the spirit of MPFB's "enhanced skin": a base tone, tinted per UV region (redder
 * lips, ears and cheeks; lighter, glossier nails), a soft sheen for the peach-fuzz rim, low clearcoat
 * for the skin's oil layer; the inside of the mouth dark and matt. Values follow MPFB's
 * `enhanced_settings.default.json`.
 */
export function createSkinMaterial(options: SkinMaterialOptions = {}): SkinMaterial {
  // The shader works in linear RGB; Color keeps linear components internally.
  const toLinear = (c: Color) => new Vector3(c.r, c.g, c.b);
  const tone = uniform(toLinear(options.tone ?? new Color(0xc99a82)));
  const material = new MeshPhysicalNodeMaterial({ roughness: 0.45, clearcoat: CLEARCOAT, clearcoatRoughness: 0.3 });
  material.sheen = SHEEN.amount;
  material.sheenRoughness = SHEEN.roughness;
  material.sheenColor = SHEEN.color.clone();
  const m = options.masks;
  if (m) {
    const base = vec3(tone);
    // Each region multiplies the tone by its tint, weighted by its mask.
    const tinted = (tint: [number, number, number]) => base.mul(vec3(...tint));
    let color = mix(base, tinted([0.97, 0.38, 0.38]), texture(m.lips).r.mul(0.55));
    color = mix(color, tinted([0.85, 0.55, 0.5]), texture(m.aureolae).r.mul(0.6));
    color = mix(color, tinted([1.0, 0.82, 0.78]), texture(m.ears).r.mul(0.25));
    color = mix(color, tinted([1.02, 0.86, 0.82]), texture(m.face).r.mul(0.2));
    color = mix(color, tinted([0.9, 0.8, 0.78]), texture(m.eyelids).r.mul(0.3));
    const nails = texture(m.fingernails).r.max(texture(m.toenails).r);
    color = mix(color, vec3(0.93, 0.8, 0.76), nails.mul(0.6));
    // Last and at full weight: MPFB's lips and ears masks carry stray texels on the mouth's faces.
    const mouth = texture(m.mouth).r;
    const skin = mouth.oneMinus();
    const { albedo, ambient, specular } = MOUTH_INTERIOR;
    material.colorNode = mix(color, vec3(albedo.r, albedo.g, albedo.b), mouth);
    material.roughnessNode = mix(nails.mul(-0.2).add(0.45), 0.8, mouth);
    material.aoNode = mix(float(1), float(ambient), mouth);
    material.specularIntensityNode = mix(float(1), float(specular), mouth);
    material.sheenNode = vec3(SHEEN.color.r, SHEEN.color.g, SHEEN.color.b).mul(skin.mul(SHEEN.amount));
    material.clearcoatNode = skin.mul(CLEARCOAT);
  } else {
    material.colorNode = tone;
  }
  return {
    material,
    setTone: (color: Color) => {
      tone.value.copy(toLinear(color));
    },
  };
}

/**
 * Loads the region masks from the app's own origin.
 * @param baseUrl folder holding `<region>.png` (default: the app's `assets/skin/`)
 */
export async function loadSkinMasks(baseUrl = `${import.meta.env.BASE_URL}assets/skin/`): Promise<SkinMasks> {
  const loader = new TextureLoader();
  const entries = await Promise.all(
    SKIN_REGIONS.map(async (name) => [name, prepareMask(await loader.loadAsync(`${baseUrl}${name}.png`))] as const),
  );
  return Object.fromEntries(entries) as SkinMasks;
}

/**
 * Readies a mask image for sampling with the model's UVs. The masks keep MPFB's image rows (row 0 at
 * the top) and the model's UVs are OpenGL's (v = 0 at the bottom), so the image is flipped on upload,
 * three.js's default. Without the flip every mask is read mirrored in v, which puts the lips' tint on
 * the left cheek and the fingernails' on the neck and upper back.
 */
export function prepareMask(mask: Texture): Texture {
  mask.flipY = true;
  mask.needsUpdate = true;
  return mask;
}
