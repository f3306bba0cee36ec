import { DirectionalLight, HemisphereLight, type Object3D } from 'three/webgpu';

/**
 * The lights a body is shown under: a warm sky/ground fill, a key light from the front right and above,
 * and a cool rim from behind. Positions in metres around a body standing at the origin.
 * @returns the three lights, to add to a scene
 */
export function createStudioLights(): Object3D[] {
  const fill = new HemisphereLight(0xf4f0ea, 0x3a3430, 1.4);
  const key = new DirectionalLight(0xffffff, 2.2);
  key.position.set(1.5, 3, 2.5);
  const rim = new DirectionalLight(0x9fb7ff, 0.8);
  rim.position.set(-2, 1.5, -2);
  return [fill, key, rim];
}
