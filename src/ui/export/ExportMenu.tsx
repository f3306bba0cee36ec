import { useRef, useState } from 'react';
import { BodyExporter } from '../../export/BodyExporter';
import type { PoseClip } from '../../export/PoseClip';
import { Kinematics } from '../../kinematics/Kinematics';
import type { Body } from '../../scene/Body';
import type { Viewer } from '../Viewer';
import './ExportMenu.css';

/** Props of {@link ExportMenu}. */
export interface ExportMenuProps {
  /** The body to export, as it is now. */
  body: Body;
  /** The viewer whose canvas the PNG screenshot is taken from (`null` before it exists). */
  viewer: Viewer | null;
  /** A motion clip to offer as an animation in the glTF, GLB and VRM files (the pose controls' clip). */
  clip?: PoseClip | null;
}

type Format = 'glb' | 'glb4' | 'gltf' | 'vrm' | 'obj' | 'png';

const FORMATS: { id: Format; label: string; title: string }[] = [
  {
    id: 'glb',
    label: 'GLB',
    title: 'Binary glTF 2.0: skinned with 8 influences per vertex, 52 expressions as morph targets',
  },
  {
    id: 'glb4',
    label: 'GLB (4 influences)',
    title: "The 4 largest influences per vertex, renormalised: for three.js's GLTFLoader, which skins with 4",
  },
  { id: 'gltf', label: 'glTF', title: 'glTF 2.0 JSON with the buffer embedded (base64), 8 influences' },
  { id: 'vrm', label: 'VRM', title: 'VRM 1.0 avatar: T-pose, humanoid bones, expression presets' },
  { id: 'obj', label: 'OBJ', title: 'Wavefront OBJ of the mesh as shown (posed), with normals and UVs' },
  { id: 'png', label: 'PNG', title: 'A screenshot of the viewer' },
];

const FILE_NAMES: Record<Format, string> = {
  glb: 'atlas-body.glb',
  glb4: 'atlas-body-4-influences.glb',
  gltf: 'atlas-body.gltf',
  vrm: 'atlas-body.vrm',
  obj: 'atlas-body.obj',
  png: 'atlas-body.png',
};

const TYPES: Record<Format, string> = {
  glb: 'model/gltf-binary',
  glb4: 'model/gltf-binary',
  gltf: 'model/gltf+json',
  vrm: 'model/gltf-binary',
  obj: 'model/obj',
  png: 'image/png',
};

function download(data: BlobPart, format: Format): void {
  const url = URL.createObjectURL(new Blob([data], { type: TYPES[format] }));
  const a = document.createElement('a');
  a.href = url;
  a.download = FILE_NAMES[format];
  a.click();
  setTimeout(() => URL.revokeObjectURL(url), 0);
}

/** The viewer's canvas as a PNG: the frame is drawn and read in one task, as WebGPU canvases need. */
function screenshot(viewer: Viewer): Promise<Blob> {
  return new Promise((resolve, reject) => {
    viewer.draw();
    viewer.renderer.domElement.toBlob(
      (blob) => (blob ? resolve(blob) : reject(new Error('the canvas gave no image'))),
      'image/png',
    );
  });
}

const message = (error: unknown) => (error instanceof Error ? error.message : String(error));

/**
 * The Export menu: the body as GLB (8 or 4 influences), glTF, VRM 1.0 or OBJ at the level shown, or
 * the viewer as PNG, downloaded by the browser. Each export evaluates the body once on the CPU
 * (docs/export.md); a failure says why on an error line and changes nothing.
 */
export function ExportMenu({ body, viewer, clip }: ExportMenuProps) {
  const [includePose, setIncludePose] = useState(true);
  const [includeClip, setIncludeClip] = useState(true);
  const [busy, setBusy] = useState<string | null>(null);
  const [error, setError] = useState<string | null>(null);
  // One exporter per model, made on the first export (it loads its own wasm instance).
  const exporter = useRef<{ model: Body['model']; ready: Promise<BodyExporter> } | null>(null);

  const run = async (format: Format) => {
    setError(null);
    setBusy(`Exporting ${FORMATS.find((f) => f.id === format)?.label}…`);
    try {
      // Let the notice paint: the evaluation below runs on this thread.
      await new Promise((resolve) => setTimeout(resolve, 0));
      if (format === 'png') {
        if (!viewer) throw new Error('the viewer is not ready');
        download(await screenshot(viewer), format);
        return;
      }
      if (exporter.current?.model !== body.model) {
        const model = body.model;
        exporter.current = { model, ready: Kinematics.load().then((k) => new BodyExporter(k, model)) };
      }
      const ex = await exporter.current.ready;
      const params = body.params.getParams();
      const level = body.level;
      const withClip = includeClip && clip ? clip : undefined;
      if (format === 'glb' || format === 'glb4') {
        const bytes = ex.toGlb(params, { level, includePose, influences: format === 'glb4' ? 4 : 8, clip: withClip });
        download(bytes as Uint8Array<ArrayBuffer>, format);
      } else if (format === 'gltf') download(ex.toGltf(params, { level, includePose, clip: withClip }), format);
      else if (format === 'vrm')
        download(ex.toVrm(params, { level, clip: withClip }) as Uint8Array<ArrayBuffer>, format);
      else download(ex.toObj(params, { level, includePose }), format);
    } catch (e) {
      exporter.current = null;
      setError(`The ${FORMATS.find((f) => f.id === format)?.label} export failed: ${message(e)}`);
    } finally {
      setBusy(null);
    }
  };

  return (
    <details className="export-menu" data-testid="export-menu">
      <summary>Export</summary>
      <div className="export-buttons">
        {FORMATS.map((f) => (
          <button
            key={f.id}
            type="button"
            title={f.title}
            disabled={busy !== null}
            data-testid={`export-${f.id}`}
            onClick={() => void run(f.id)}
          >
            {f.label}
          </button>
        ))}
      </div>
      <label className="export-pose">
        <input type="checkbox" checked={includePose} onChange={(e) => setIncludePose(e.target.checked)} /> Include the
        pose (glTF, GLB, OBJ; VRM is always in a T-pose)
      </label>
      {clip && (
        <label className="export-pose">
          <input type="checkbox" checked={includeClip} onChange={(e) => setIncludeClip(e.target.checked)} /> Include the
          clip “{clip.name ?? 'clip'}” as an animation
        </label>
      )}
      <p className="export-note">
        three.js skins with 4 influences per vertex: use “GLB (4 influences)” there. Exports the level shown.
      </p>
      {busy && (
        <p className="export-busy" role="status">
          {busy}
        </p>
      )}
      {error && (
        <p className="export-error" role="alert" data-testid="export-error">
          {error}
        </p>
      )}
    </details>
  );
}
