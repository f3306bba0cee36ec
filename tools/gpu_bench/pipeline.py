"""The viewer's GPU evaluation (src/gpu/BodyEvaluator.ts) driven from Python with wgpu-native: the
same WGSL files from shaders/, the same bind-group layouts and uniform packing (src/gpu/layouts.ts),
the same stages in the same order, one compute pass per stage with timestamp queries. It exists so
that the kernels can be timed on a machine that has a GPU but no browser.
"""
from pathlib import Path

import numpy as np
import wgpu

from tools.gpu_bench.levels import LEVEL_NAMES, corrective_tables, vertex_major_basis

SHADERS = Path(__file__).resolve().parents[2] / "shaders"
WORKGROUP = 64
RO, RW, UNIFORM = "read-only-storage", "storage", "uniform"
# Binding kinds per group, in binding order, as each *Pass.ts declares them.
KERNELS = {
    "blend_add": [[RO, RO, UNIFORM], [RO], [RW]],
    "corrective_add": [[RO, RO, RO, RO, UNIFORM], [RO, RO], [RW]],
    "subdivide": [[RO, RO, RO, UNIFORM], [RO], [RW]],
    "skin_lbs": [[RO, RO, UNIFORM], [RO, RO], [RW]],
    "face_normals": [[RO, UNIFORM], [RO], [RW]],
    "quad_normals": [[RO, RO, RO, UNIFORM], [RO, RO], [RW, RW]],
}
STORAGE = wgpu.BufferUsage.STORAGE | wgpu.BufferUsage.COPY_DST | wgpu.BufferUsage.COPY_SRC


class Kernel:
    """One WGSL compute kernel: its pipeline and one bind-group layout per group."""

    def __init__(self, device, name):
        self.device = device
        self.layouts = [
            device.create_bind_group_layout(entries=[
                {"binding": b, "visibility": wgpu.ShaderStage.COMPUTE, "buffer": {"type": kind}}
                for b, kind in enumerate(kinds)
            ])
            for kinds in KERNELS[name]
        ]
        module = device.create_shader_module(label=name, code=(SHADERS / f"{name}.wgsl").read_text())
        self.pipeline = device.create_compute_pipeline(
            label=name,
            layout=device.create_pipeline_layout(bind_group_layouts=self.layouts),
            compute={"module": module, "entry_point": "main"},
        )

    def bind(self, group, buffers):
        return self.device.create_bind_group(layout=self.layouts[group], entries=[
            {"binding": b, "resource": {"buffer": buf, "offset": 0, "size": buf.size}} for b, buf in enumerate(buffers)
        ])

    def dispatch(self, compute_pass, groups, invocations):
        if invocations == 0:
            return
        compute_pass.set_pipeline(self.pipeline)
        for i, group in enumerate(groups):
            compute_pass.set_bind_group(i, group)
        compute_pass.dispatch_workgroups((invocations + WORKGROUP - 1) // WORKGROUP)


class Timer:
    """GPU milliseconds of labelled passes from timestamp queries (src/gpu/StageTimer.ts)."""

    def __init__(self, device, capacity=32):
        self.device = device
        self.query_set = device.create_query_set(type=wgpu.QueryType.timestamp, count=2 * capacity)
        self.resolved = device.create_buffer(size=16 * capacity,
                                             usage=wgpu.BufferUsage.QUERY_RESOLVE | wgpu.BufferUsage.COPY_SRC)
        self.labels = []

    def writes(self, label):
        if len(self.labels) >= self.query_set.count // 2:
            raise RuntimeError(f"Timer: more than {self.query_set.count // 2} passes")
        i = len(self.labels)
        self.labels.append(label)
        return {"query_set": self.query_set, "beginning_of_pass_write_index": 2 * i, "end_of_pass_write_index": 2 * i + 1}

    def resolve(self, encoder):
        if self.labels:
            encoder.resolve_query_set(self.query_set, 0, 2 * len(self.labels), self.resolved, 0)

    def read(self):
        """Each label's GPU ms since the last read, and the span from the first pass's start to the
        last one's end (gaps between passes included); wgpu reports timestamps in nanoseconds."""
        labels, self.labels = self.labels, []
        if not labels:
            return {}, 0.0
        raw = np.frombuffer(self.device.queue.read_buffer(self.resolved, 0, 16 * len(labels)), dtype=np.uint64)
        ticks = raw.astype(np.int64)  # a timestamp out of order then reads negative instead of wrapping
        stages = {label: float(ticks[2 * i + 1] - ticks[2 * i]) / 1e6 for i, label in enumerate(labels)}
        return stages, float(ticks[-1] - ticks[0]) / 1e6


class Gpu:
    """A wgpu device with the six kernels. ``adapter_info`` names the card."""

    def __init__(self, power_preference="high-performance"):
        adapter = wgpu.gpu.request_adapter_sync(power_preference=power_preference)
        if adapter is None:
            raise RuntimeError("no WebGPU adapter (wgpu-native found no Vulkan/Metal/D3D12 device)")
        self.adapter_info = dict(adapter.info)
        self.timestamps = "timestamp-query" in adapter.features
        limits = {"max-storage-buffer-binding-size": adapter.limits["max-storage-buffer-binding-size"],
                  "max-buffer-size": adapter.limits["max-buffer-size"]}
        self.device = adapter.request_device_sync(
            required_features=["timestamp-query"] if self.timestamps else [], required_limits=limits)
        self.kernels = {name: Kernel(self.device, name) for name in KERNELS}
        self._fence = self.empty(4)

    def upload(self, array, usage=STORAGE):
        data = np.ascontiguousarray(array).tobytes()
        data += b"\0" * (max(16, (len(data) + 3) // 4 * 4) - len(data))
        return self.device.create_buffer_with_data(data=data, usage=usage)

    def uniform(self, *words):
        return self.upload(np.array(list(words) + [0] * (4 - len(words)), dtype=np.uint32), wgpu.BufferUsage.UNIFORM)

    def empty(self, floats):
        return self.device.create_buffer(size=max(16, 4 * floats), usage=STORAGE)

    def read(self, buffer, floats):
        return np.frombuffer(self.device.queue.read_buffer(buffer, 0, 4 * floats), dtype=np.float32).copy()

    def wait(self):
        """Returns when the queue has finished everything submitted: a 16-byte read-back, which is
        ordered after it (wgpu 0.32's on_submitted_work_done fails on wgpu-native's callback type)."""
        self.device.queue.read_buffer(self._fence, 0, 16)


class SharedModel:
    """Model and level data uploaded once (src/gpu/BodyModelGpu.ts): bases, corrective tables,
    stencils, skin weights and topology of every level in ``levels``."""

    def __init__(self, gpu, model, levels):
        self.gpu = gpu
        t = model.t
        self.vertex_count = len(t["template.vertices"])
        self.joint_count = len(t["skeleton.parents"])
        self.template = gpu.upload(t["template.vertices"].astype(np.float32))
        self.blends = {}
        bases = [("surface", t["shape.basis"], np.arange(self.vertex_count))]
        if "expression.basis" in t:
            bases.append(("expressions", t["expression.basis"], t["expression.vertexIndices"]))
        for name, basis, rows in bases:
            n = basis.shape[0]
            slots = (n + 3) // 4 * 4
            self.blends[name] = (n, slots, len(rows), gpu.kernels["blend_add"].bind(0, [
                gpu.upload(vertex_major_basis(basis, slots)), gpu.upload(rows.astype(np.uint32)),
                gpu.uniform(len(rows), slots)]))
        pc = model.meta.get("learned", {}).get("poseCorrectives")
        self.groups, self.width = (pc["groups"], pc["outputWidth"]) if pc else (0, 0)
        self.padded = (self.width + 3) // 4 * 4
        self.touched, self.correctives = 0, None
        if pc:
            touched, start, entries, p = corrective_tables(
                t["poseCorrectives.groupVertexStart"], t["poseCorrectives.groupVertices"], t["poseCorrectives.P"],
                self.width, self.padded)
            self.touched = len(touched)
            self.correctives = gpu.kernels["corrective_add"].bind(0, [
                gpu.upload(touched), gpu.upload(start), gpu.upload(entries), gpu.upload(p),
                gpu.uniform(len(touched), self.padded)])
        self.levels = {}
        for level in levels:
            stencil = None
            if level.stencil is not None:
                s = level.stencil.tocsr()
                stencil = gpu.kernels["subdivide"].bind(0, [
                    gpu.upload(s.indptr.astype(np.uint32)), gpu.upload(s.indices.astype(np.uint32)),
                    gpu.upload(s.data.astype(np.float32)), gpu.uniform(s.shape[0])])
            skin = gpu.kernels["skin_lbs"].bind(0, [
                gpu.upload(level.joints), gpu.upload(level.weights), gpu.uniform(level.vertex_count, self.joint_count)])
            faces = gpu.kernels["face_normals"].bind(0, [gpu.upload(level.quads), gpu.uniform(len(level.quads))])
            gather = gpu.kernels["quad_normals"].bind(0, [
                gpu.upload(level.face_offsets), gpu.upload(level.vertex_faces), gpu.upload(level.render_vertices),
                gpu.uniform(len(level.render_vertices))])
            self.levels[level.name] = (level, stencil, skin, faces, gather)


class Body:
    """One body at one level (src/gpu/BodyEvaluator.ts): its buffers, bind groups and stages."""

    def __init__(self, shared, level_name):
        self.shared, gpu, k = shared, shared.gpu, shared.gpu.kernels
        v = shared.vertex_count
        chain = [shared.levels[n] for n in LEVEL_NAMES[: LEVEL_NAMES.index(level_name) + 1]]
        top = chain[-1][0]
        self.render_count = len(top.render_vertices)
        self.surface = gpu.empty(shared.blends["surface"][1])
        self.expression = gpu.empty(shared.blends["expressions"][1]) if "expressions" in shared.blends else None
        self.transforms = gpu.empty(16 * shared.joint_count)
        self.h = gpu.empty(shared.groups * shared.padded)
        self.identity, self.expressed, self.corrected = gpu.empty(3 * v), gpu.empty(3 * v), gpu.empty(3 * v)
        rests = [self.corrected] + [gpu.empty(3 * lv.vertex_count) for lv, *_ in chain[1:]]
        self.skinned = gpu.empty(3 * top.vertex_count)
        self.positions, self.normals = gpu.empty(3 * self.render_count), gpu.empty(3 * self.render_count)
        face_normals = gpu.empty(4 * len(top.quads))
        self.subdivisions = [(lv.name, lv.vertex_count, stencil, k["subdivide"].bind(1, [rests[i]]),
                              k["subdivide"].bind(2, [rests[i + 1]])) for i, (lv, stencil, *_) in enumerate(chain[1:])]
        _, _, skin, faces, gather = chain[-1]
        self.bindings = {
            "surface": [shared.blends["surface"][3], k["blend_add"].bind(1, [self.surface]),
                        k["blend_add"].bind(2, [self.identity])],
            "expressions": [shared.blends["expressions"][3], k["blend_add"].bind(1, [self.expression]),
                            k["blend_add"].bind(2, [self.expressed])] if self.expression else None,
            "correctives": [shared.correctives, k["corrective_add"].bind(1, [self.h, self.expressed]),
                            k["corrective_add"].bind(2, [self.corrected])] if shared.correctives else None,
            "skin": [skin, k["skin_lbs"].bind(1, [rests[-1], self.transforms]), k["skin_lbs"].bind(2, [self.skinned])],
            "faces": [faces, k["face_normals"].bind(1, [self.skinned]), k["face_normals"].bind(2, [face_normals])],
            "gather": [gather, k["quad_normals"].bind(1, [self.skinned, face_normals]),
                       k["quad_normals"].bind(2, [self.positions, self.normals])],
        }
        self.top = top

    def set(self, surface=None, expressions=None, transforms=None, h=None):
        """Uploads parameters: β^s [N_s], β^f [N_f], G [J,4,4] column-major, MLP outputs h [G,C]."""
        q, s = self.shared.gpu.device.queue, self.shared

        def padded(values, slots):
            # Shorter arrays leave the rest at zero, as BodyEvaluator's do; the slots past N stay zero.
            out = np.zeros(slots, dtype=np.float32)
            out[: len(values)] = values
            return out.tobytes()

        if surface is not None:
            q.write_buffer(self.surface, 0, padded(surface, s.blends["surface"][1]))
        if expressions is not None and self.expression is not None:
            q.write_buffer(self.expression, 0, padded(expressions, s.blends["expressions"][1]))
        if transforms is not None:
            q.write_buffer(self.transforms, 0, np.asarray(transforms, dtype=np.float32).tobytes())
        if h is not None and s.groups:
            rows = np.zeros((s.groups, s.padded), dtype=np.float32)
            rows[:, : s.width] = np.asarray(h, dtype=np.float32).reshape(s.groups, s.width)
            q.write_buffer(self.h, 0, rows.tobytes())

    def encode(self, encoder, full, timer=None):
        """Records a full update (surface, expressions, then the pose stages) or a pose-only one."""
        s, k, nbytes = self.shared, self.shared.gpu.kernels, 12 * self.shared.vertex_count

        def stage(label, *dispatches):
            compute = encoder.begin_compute_pass(timestamp_writes=timer.writes(label) if timer else None)
            for kernel, groups, invocations in dispatches:
                k[kernel].dispatch(compute, groups, invocations)
            compute.end()

        b = self.bindings
        if full:
            encoder.copy_buffer_to_buffer(s.template, 0, self.identity, 0, nbytes)
            stage("surface", ("blend_add", b["surface"], s.blends["surface"][2]))
            encoder.copy_buffer_to_buffer(self.identity, 0, self.expressed, 0, nbytes)
            if b["expressions"]:
                stage("expressions", ("blend_add", b["expressions"], s.blends["expressions"][2]))
        encoder.copy_buffer_to_buffer(self.expressed, 0, self.corrected, 0, nbytes)
        if b["correctives"]:
            stage("correctives", ("corrective_add", b["correctives"], s.touched))
        for name, rows, stencil, coarse, fine in self.subdivisions:
            stage(f"subdivide-{name}", ("subdivide", [stencil, coarse, fine], rows))
        stage("skin", ("skin_lbs", b["skin"], self.top.vertex_count))
        # One pass for both normals kernels, as BodyEvaluator records them.
        stage("normals", ("face_normals", b["faces"], len(self.top.quads)),
              ("quad_normals", b["gather"], self.render_count))

    def read(self):
        """The drawn [R,3] positions and normals, read back (checks only)."""
        gpu = self.shared.gpu
        return (gpu.read(self.positions, 3 * self.render_count).reshape(-1, 3),
                gpu.read(self.normals, 3 * self.render_count).reshape(-1, 3))
