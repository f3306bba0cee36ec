import { CylinderGeometry, Mesh, MeshStandardNodeMaterial } from 'three/webgpu';

/** The seat's radius, metres. */
const RADIUS = 0.18;
/** Shorter than this (metres) and there is nothing to sit on: the stool hides. */
const LOWEST = 0.05;

/**
 * A round stool from the floor up to a seat height, for a seated body to sit on (the "Sitting" preset
 * otherwise sits on air: the body stands on its lowest point, the feet). A child of the body, so it
 * moves with it; {@link Stool.place} puts it under the seat each time the body is evaluated.
 */
export class Stool extends Mesh<CylinderGeometry, MeshStandardNodeMaterial> {
  constructor() {
    super(
      new CylinderGeometry(RADIUS, RADIUS * 0.9, 1, 32),
      new MeshStandardNodeMaterial({ color: 0x7a5a3c, roughness: 0.7 }),
    );
    this.name = 'stool';
    this.visible = false;
  }

  /**
   * Puts the stool's top at `top` and its foot at `floor` under `(x, z)` (metres, the body's own frame);
   * hides it where it would be shorter than 5 cm or a value is not finite.
   */
  place(x: number, z: number, top: number, floor: number): void {
    const height = top - floor;
    if (!(height >= LOWEST) || !Number.isFinite(x) || !Number.isFinite(z) || !Number.isFinite(height)) {
      this.visible = false;
      return;
    }
    this.visible = true;
    this.scale.set(1, height, 1);
    this.position.set(x, floor + height / 2, z);
  }

  /** Frees the geometry and material. */
  override dispose(): void {
    this.geometry.dispose();
    this.material.dispose();
  }
}
