import { float, mix, smoothstep, uniform, uv, vec2, vec3 } from 'three/tsl';
import { Color, MeshPhysicalNodeMaterial, Vector3 } from 'three/webgpu';

/**
 * Texture coordinates of the front pole of MakeHuman's left and right eyeball (`mesh.uvs` of the
 * eyes part, measured from the default model: the vertex facing +Z), and the uv distances from it
 * at which the iris and pupil end (≈ 30° and 12° from the eye's axis on that mesh's uv layout).
 */
const POLES = [vec2(0.765588, 0.950768), vec2(0.807821, 0.950768)];
const IRIS = 0.0019;
const PUPIL = 0.0008;

/** An eye material and the way to change its iris colour live. */
export interface EyeMaterial {
  /** The material for the eyes part of a `BodyMesh`. */
  material: MeshPhysicalNodeMaterial;
  /** Changes the iris colour (sRGB). */
  setIris(color: Color): void;
}

/** Glossy eyeballs: white sclera, a coloured iris darkening to its rim, a black pupil, a clear coat. */
export function createEyeMaterial(iris = new Color(0x4a6a8a)): EyeMaterial {
  const irisColor = uniform(new Vector3(iris.r, iris.g, iris.b));
  const d = uv().distance(POLES[0]).min(uv().distance(POLES[1]));
  const sclera = vec3(0.88, 0.86, 0.83);
  const irisRim = smoothstep(float(PUPIL), float(IRIS), d);
  let color = mix(vec3(irisColor), vec3(irisColor).mul(0.45), irisRim);
  color = mix(vec3(0.02, 0.02, 0.02), color, smoothstep(float(PUPIL * 0.85), float(PUPIL), d));
  color = mix(color, sclera, smoothstep(float(IRIS * 0.92), float(IRIS), d));
  const material = new MeshPhysicalNodeMaterial({ roughness: 0.35, clearcoat: 1, clearcoatRoughness: 0.05 });
  material.colorNode = color;
  return {
    material,
    setIris: (c: Color) => {
      irisColor.value.set(c.r, c.g, c.b);
    },
  };
}
