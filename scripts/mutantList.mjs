// The bugs that scripts/mutants.mjs applies, one at a time: each replaces `find` (exactly one match in
// `file`) with `replace` and runs `command`, which must then fail. Keep `find` short and specific.
const vitest = (project, ...files) => ['node_modules/.bin/vitest', 'run', '--project', project, ...files];
const pytest = (...files) => ['tools/.venv/bin/python', '-m', 'pytest', '-q', ...files];
/**
 * Rounds a float32 to bfloat16's 8 significant bits. The bases are stored in float16 since format 2, so
 * rounding them to float16 again changes nothing: the precision bug these mutants stand for is now a
 * narrower type than the stored one.
 */
const toBfloat16 =
  '(x) => { const u = new Uint32Array(Float32Array.of(x).buffer); u[0] = (u[0] + 0x8000) & 0xffff0000; ' +
  'return new Float32Array(u.buffer)[0]; }';

/** @type {{ name: string, bug: string, file: string, find: string, replace: string, command: string[] }[]} */
export const MUTANTS = [
  {
    name: 'blend-basis-bf16',
    bug: 'the blend basis rounded to bfloat16 at upload',
    file: 'src/gpu/BlendPass.ts',
    find: 'vertexMajor[i * slots + n] = b.basis[from + i];',
    replace: `vertexMajor[i * slots + n] = (${toBfloat16})(b.basis[from + i]);`,
    command: vitest('browser', 'tests/browser/gpu_vs_cpu.test.ts'),
  },
  {
    name: 'rerun-every-stage',
    bug: 'every stage rerun on a pose change',
    file: 'src/gpu/BodyEvaluator.ts',
    find: 'if (!this.dirty) return false;',
    replace: 'if (!this.dirty) return false;\n    this.surfaceDirty = true;',
    command: vitest('browser', 'tests/browser/body_evaluator.test.ts'),
  },
  {
    name: 'lod-smallest-weights',
    bug: 'the 8 smallest skin weights kept at a finer level instead of the 8 largest',
    file: 'src/model/lod.ts',
    find: 'touched.sort((a, b) => sum[b] - sum[a] || a - b);',
    replace: 'touched.sort((a, b) => sum[a] - sum[b] || a - b);',
    command: vitest('node', 'tests/node/lod.test.ts'),
  },
  {
    name: 'overlay-black-at-rest',
    bug: 'the skeleton overlay draws unchanged bones black instead of white',
    file: 'src/scene/SkeletonOverlay.ts',
    find: 'const NEUTRAL = new Color(0xf2f2f2);',
    replace: 'const NEUTRAL = new Color(0x000000);',
    command: vitest('node', 'tests/node/skeleton_overlay.test.ts'),
  },
  {
    name: 'levels-not-cached',
    bug: 'every body uploads its own copy of a level',
    file: 'src/gpu/BodyModelGpu.ts',
    find: 'if (cached) return cached;',
    replace: '',
    command: vitest('browser', 'tests/browser/body_sharing.test.ts'),
  },
  {
    name: 'stage-timer-swapped',
    bug: "StageTimer writes a pass's start and end timestamps the wrong way round",
    file: 'src/gpu/StageTimer.ts',
    find: 'beginningOfPassWriteIndex: 2 * i, endOfPassWriteIndex: 2 * i + 1',
    replace: 'beginningOfPassWriteIndex: 2 * i + 1, endOfPassWriteIndex: 2 * i',
    command: vitest('browser', 'tests/browser/stage_timer.test.ts'),
  },
  {
    name: 'cpu-basis-bf16',
    bug: "the CPU evaluator's surface basis rounded to bfloat16",
    file: 'src/model/toModelSource.ts',
    find: "surface: { basis: model.f32('shape.basis'), rows: all, componentCount: S },",
    replace: `surface: { basis: model.f32('shape.basis').map(${toBfloat16}), rows: all, componentCount: S },`,
    command: vitest('node', 'tests/node/kinematics_shared_fixtures.test.ts'),
  },
  {
    name: 'mlp-on-skeleton-edit',
    bug: "the correctives' MLP rerun on a skeleton or translation edit, which it does not read",
    file: 'src/kinematics/BodyRig.ts',
    find: 'if (pose && crate) this.evaluateMlp();',
    replace: 'if (crate) this.evaluateMlp();',
    command: vitest('node', 'tests/node/body_rig.test.ts'),
  },
  {
    name: 'ort-pose-not-held',
    bug: "a pose drawn before onnxruntime-web's h for it is in",
    file: 'src/scene/GpuBodyBackend.ts',
    find: 'if (this.ort && (rig.pose || this.holding)) {',
    replace: 'if (this.ort && rig.pose && false) {',
    command: vitest('browser', 'tests/browser/body_ort.test.ts'),
  },
  {
    name: 'catmull-clark-vertex-rule',
    bug: "Catmull-Clark's vertex rule with twice the face points' weight",
    file: 'src/model/catmullClark.ts',
    find: 'addFacePoint(row, f, 1 / (n * vertexFaces[v].length));',
    replace: 'addFacePoint(row, f, 2 / (n * vertexFaces[v].length));',
    command: vitest('node', 'tests/node/subdivision_fixture.test.ts'),
  },
  {
    name: 'gpu-bench-basis-bf16',
    bug: 'tools/gpu_bench uploads the blend basis rounded to bfloat16',
    file: 'tools/gpu_bench/pipeline.py',
    find: 'gpu.upload(vertex_major_basis(basis, slots))',
    replace:
      'gpu.upload(vertex_major_basis(((np.ascontiguousarray(basis, dtype=np.float32).view(np.uint32) + 0x8000) ' +
      '& 0xFFFF0000).view(np.float32), slots))',
    command: pytest('tools/tests/test_gpu_bench.py'),
  },
  {
    name: 'reference-surface-moves-joints',
    bug: "the Python reference's joints shifted by the surface's mean offset",
    file: 'tools/atlas_ref/forward.py',
    find: '    g = skinning_transforms(world, rest_world)',
    replace:
      "    world = world.copy()\n    world[:, :3, 3] += (x_rest - model.t['template.vertices']).mean(axis=0)\n" +
      '    g = skinning_transforms(world, rest_world)',
    command: pytest('tools/tests/test_model_invariants.py'),
  },
  {
    name: 'fit-root-rotation-jacobian-sign',
    bug: "the fitter's root-rotation columns with the wrong sign (−[q − p]× transposed)",
    file: 'src/fit/solve/BodyKeypointModel.ts',
    find: '[0, rel[2], -rel[1]],',
    replace: '[0, -rel[2], rel[1]],',
    command: vitest('node', 'tests/node/fit_jacobians.test.ts'),
  },
  {
    name: 'fit-decoder-tangent-slope',
    bug: "the pose decoder's Jacobian ignores LeakyReLU's slope",
    file: 'src/fit/solve/PoseDecoder.ts',
    find: 'nt[k * outputs + o] = hidden && out[o] < 0 ? SLOPE * acc : acc;',
    replace: 'nt[k * outputs + o] = acc;',
    command: vitest('node', 'tests/node/fit_decoder.test.ts'),
  },
  {
    name: 'fit-depth-half-projection',
    bug: "the depth term removes only half of the detections' best scale and offset",
    file: 'src/fit/solve/KeypointFitProblem.ts',
    find: 'p[i * N + j] = (i === j ? 1 : 0) - h;',
    replace: 'p[i * N + j] = (i === j ? 1 : 0) - 0.5 * h;',
    command: vitest('node', 'tests/node/fit_jacobians.test.ts'),
  },
  {
    name: 'fit-geman-mcclure-unweighted',
    bug: 'the keypoint terms drop the Geman–McClure reweighting (plain least squares in the Jacobian)',
    file: 'src/fit/solve/gemanMcClure.ts',
    find: 'return (Math.sqrt(c) * tau2) / (tau2 + s);',
    replace: 'return Math.sqrt(c);',
    command: vitest('node', 'tests/node/fit_jacobians.test.ts'),
  },
  {
    name: 'fit-expression-skin-transposed',
    bug: "the face's expression Jacobian skins with the transposed rotations",
    file: 'src/fit/solve/FaceExpressionModel.ts',
    find: 'M[3 * row + col] += w * G[g + 4 * col + row];',
    replace: 'M[3 * row + col] += w * G[g + 4 * row + col];',
    command: vitest('node', 'tests/node/fit_expression.test.ts'),
  },
  {
    name: 'fit-app-not-applied',
    bug: "the Fit panel shows the result but never sets the body's parameters",
    file: 'src/ui/FitPanel.tsx',
    find: 'body.params.setParams({ ...result.fit.parameters, pose: { rotations, translation: before.pose.translation } });',
    replace: 'void rotations;',
    command: vitest('e2e', 'tests/e2e/fit.test.ts'),
  },
  {
    name: 'photo-orientation-ignored',
    bug: "a photo's EXIF orientation is left unapplied where the browser's decoder does not apply it",
    file: 'src/fit/photo/loadPhoto.ts',
    find: '!(await decoderAppliesOrientation(format))',
    replace: 'false',
    command: vitest('browser', 'tests/browser/photo_load.test.ts'),
  },
  {
    name: 'fit-face-mesh-off-by-one',
    bug: 'the face keypoints take the face mesh landmark after the one model.json names',
    file: 'src/fit/solve/FitWorkerHost.ts',
    find: 'keypoints.push(i === undefined ? 0 : mesh[2 * i], i === undefined ? 0 : mesh[2 * i + 1]);',
    replace: 'keypoints.push(i === undefined ? 0 : mesh[2 * i + 2], i === undefined ? 0 : mesh[2 * i + 3]);',
    command: vitest('node', 'tests/node/face_mesh_map.test.ts'),
  },
  {
    name: 'fit-mesh-upside-down',
    bug: "the fitted mesh drawn over the photo is projected with the image's v axis up",
    file: 'src/fit/solve/FitWorkerHost.ts',
    find: 'return { positions, pixels: Float32Array.from(uv) };',
    replace: 'return { positions, pixels: Float32Array.from(uv, (x, i) => (i % 2 ? height - x : x)) };',
    command: vitest('node', 'tests/node/fit_worker_host.test.ts'),
  },
  {
    name: 'export-ibm-without-rest',
    bug: "the export's inverse bind matrices are the posed joints' inverses, not the template rest's",
    file: 'src/export/bakeBody.ts',
    find: 'multiply(invertAffine(world.subarray(j * 16, j * 16 + 16)), skinning.subarray(j * 16, j * 16 + 16)),',
    replace: 'invertAffine(world.subarray(j * 16, j * 16 + 16)),',
    command: vitest('node', 'tests/node/export_gltf.test.ts'),
  },
  {
    name: 'export-smallest-influences',
    bug: 'the export lists the influences smallest first, so the 4-influence file keeps the 4 smallest',
    file: 'src/export/buildGltf.ts',
    find: 'order.sort((a, b) => weights[v + b] - weights[v + a]);',
    replace: 'order.sort((a, b) => weights[v + a] - weights[v + b]);',
    command: vitest('node', 'tests/node/export_gltf.test.ts'),
  },
  {
    name: 'export-expression-twice',
    bug: 'the export leaves the expression in the rest vertices and also sets it as morph weights',
    file: 'src/export/bakeBody.ts',
    find: 'rest[v * 3 + c] -= w * e.deltas[i * 3 + c];',
    replace: 'rest[v * 3 + c] -= 0 * w * e.deltas[i * 3 + c];',
    command: vitest('node', 'tests/node/export_gltf.test.ts'),
  },
  {
    name: 'vrm-arms-crossed',
    bug: "the VRM T-pose points the body's left arm to -X",
    file: 'src/export/vrm.ts',
    find: "const x = s === 'L' ? 1 : -1;",
    replace: "const x = s === 'L' ? -1 : 1;",
    command: vitest('node', 'tests/node/export_gltf.test.ts'),
  },
  {
    name: 'girth-without-hull',
    bug: "a girth measured along the section's outline instead of its convex hull (into the hollows)",
    file: 'src/measure/BodyMeasurer.ts',
    find: 'return loop ? perimeter(convexHull(loop)) : null;',
    replace: 'return loop ? perimeter(loop) + 0 * convexHull(loop).length : null;',
    command: vitest('node', 'tests/node/measure_model.test.ts'),
  },
  {
    name: 'girth-scan-coarse-only',
    bug: 'the hip and waist planes searched every 1 cm only, without the 2 mm refinement',
    file: 'src/measure/BodyMeasurer.ts',
    find: 'for (let k = found.k - COARSE + 1; k < found.k + COARSE; k++) if (k !== found.k) visit(k);',
    replace: '',
    command: vitest('node', 'tests/node/measure_model.test.ts'),
  },
  {
    name: 'solve-ignores-ranges',
    bug: "'Set … to' moves bone lengths past their attribute ranges (the crate then clamps them silently)",
    file: 'src/measure/solveLength.ts',
    find: 'const clampShift = (k: number, s: number) => Math.min(high[k], Math.max(low[k], s));',
    replace: 'const clampShift = (_k: number, s: number) => s;',
    command: vitest('node', 'tests/node/measure_model.test.ts'),
  },
];
