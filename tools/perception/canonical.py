"""A canonical form of an ONNX graph, so that the conversion writes the same bytes on every run.

tf2onnx's optimizer visits nodes in an order that varies between runs (it keeps Python sets of graph
objects), so the same graph comes out with its nodes in another order and with other numbers in the
names it makes (`const_fold_opt__709`, `new_shape__414`). Here every value gets a structural hash
(what computes it, from what: op type, attributes, the inputs' hashes; an initializer's dtype, shape
and bytes) once the nodes that change nothing are gone (the optimizer leaves one identity Reshape
or another, by run); the nodes are sorted topologically with ties broken by that hash, initializers
are put in order of first use, twins (nodes that compute the same thing from the same inputs) are merged, and
every name but the graph's inputs and outputs is made from that order (`conv_12`, `const_40`): tf2onnx
also merges twins itself and keeps either one's TFLite name, by run.
"""

import hashlib
import heapq
import re

import onnx
from onnx import numpy_helper, shape_inference

_NUMBER = re.compile(r"__\d+")


def _digest(*parts: bytes) -> bytes:
    h = hashlib.sha256()
    for p in parts:
        h.update(len(p).to_bytes(8, "little"))
        h.update(p)
    return h.digest()


def _is_identity(node, shapes: dict, constants: dict) -> bool:
    """Whether a node passes its input through unchanged: Identity, a Transpose by the identity
    permutation, a Reshape to the static shape its input already has."""
    if node.op_type == "Identity":
        return True
    if node.op_type == "Transpose":
        perm = next((list(a.ints) for a in node.attribute if a.name == "perm"), None)
        return perm is not None and perm == list(range(len(perm)))
    if node.op_type == "Reshape" and node.input[1] in constants:
        target = [int(d) for d in numpy_helper.to_array(constants[node.input[1]])]
        have = shapes.get(node.input[0])
        return have is not None and all(d > 0 for d in have) and target == have
    return False


def _drop_identities(model: onnx.ModelProto) -> None:
    """Remove the nodes that change nothing. tf2onnx's optimizer removes most identity Reshapes of
    [1,C,1,1] tensors, but which ones depends on the order it visits them in."""
    graph = model.graph
    inferred = shape_inference.infer_shapes(model).graph
    shapes = {}
    for v in list(inferred.value_info) + list(inferred.input) + list(inferred.output):
        dims = v.type.tensor_type.shape.dim
        if all(d.HasField("dim_value") for d in dims):
            shapes[v.name] = [d.dim_value for d in dims]
    constants = {t.name: t for t in graph.initializer}
    outputs = {v.name for v in graph.output}
    alias, kept = {}, []
    for n in graph.node:
        if n.output[0] not in outputs and _is_identity(n, shapes, constants):
            alias[n.output[0]] = alias.get(n.input[0], n.input[0])
        else:
            kept.append(n)
    for n in kept:
        for k, x in enumerate(n.input):
            n.input[k] = alias.get(x, x)
    del graph.node[:]
    graph.node.extend(kept)


def _merge_duplicates(graph, node_hash: dict) -> list[bytes]:
    """Keep one of each set of nodes that compute the same thing from the same inputs (tf2onnx leaves
    such twins, e.g. two MaxPools of one tensor, and which twin a consumer reads varies by run).
    Returns the kept nodes' hashes, in the graph's order."""
    outputs = {v.name for v in graph.output}
    keep = {}
    for i, n in enumerate(graph.node):
        if any(o in outputs for o in n.output) or n.op_type.startswith("Random"):
            continue
        key = (_NUMBER.sub("", n.name), n.name)
        j = keep.get(node_hash[i])
        if j is None or key < (_NUMBER.sub("", graph.node[j].name), graph.node[j].name):
            keep[node_hash[i]] = i
    alias, kept, hashes = {}, [], []
    for i, n in enumerate(graph.node):
        j = keep.get(node_hash[i], i)
        if j != i:
            alias.update(zip(n.output, graph.node[j].output))
        else:
            kept.append(n)
            hashes.append(node_hash[i])
    for n in kept:
        for k, x in enumerate(n.input):
            n.input[k] = alias.get(x, x)
    del graph.node[:]
    graph.node.extend(kept)
    return hashes


def canonicalize(model: onnx.ModelProto) -> onnx.ModelProto:
    """The same graph with nodes, initializers and tf2onnx's numbered names in a canonical order."""
    out = onnx.ModelProto()
    out.CopyFrom(model)
    graph = out.graph
    if any(a.type in (onnx.AttributeProto.GRAPH, onnx.AttributeProto.GRAPHS) for n in graph.node for a in n.attribute):
        raise ValueError("graphs with subgraphs (If, Loop) are not canonicalized")
    _drop_identities(out)
    value_hash = {"": b"none"}
    for v in graph.input:
        value_hash[v.name] = _digest(b"input", v.name.encode())
    for t in graph.initializer:
        header = onnx.TensorProto()
        header.CopyFrom(t)
        header.name = ""
        value_hash[t.name] = _digest(b"init", header.SerializeToString(deterministic=True))
    producers = {o: i for i, n in enumerate(graph.node) for o in n.output}
    node_hash = {}

    def hash_node(i: int) -> bytes:
        # Iterative post-order: tf2onnx graphs are a few hundred nodes deep.
        stack = [i]
        while stack:
            j = stack[-1]
            if j in node_hash:
                stack.pop()
                continue
            pending = [producers[x] for x in graph.node[j].input if x not in value_hash and producers[x] not in node_hash]
            if pending:
                stack.extend(pending)
                continue
            n = graph.node[j]
            attrs = [a.SerializeToString(deterministic=True) for a in sorted(n.attribute, key=lambda a: a.name)]
            h = _digest(b"node", n.op_type.encode(), n.domain.encode(), *attrs, *(value_hash[x] for x in n.input))
            node_hash[j] = h
            for k, o in enumerate(n.output):
                value_hash[o] = _digest(h, str(k).encode())
            stack.pop()
        return node_hash[i]

    for i in range(len(graph.node)):
        hash_node(i)
    node_hash = dict(enumerate(_merge_duplicates(graph, node_hash)))
    producers = {o: i for i, n in enumerate(graph.node) for o in n.output}
    consumers = {i: [] for i in range(len(graph.node))}
    waiting = {}
    for i, n in enumerate(graph.node):
        deps = {producers[x] for x in n.input if x in producers}
        waiting[i] = len(deps)
        for d in deps:
            consumers[d].append(i)
    ready = [(node_hash[i], i) for i, w in waiting.items() if w == 0]
    heapq.heapify(ready)
    order = []
    while ready:
        _, i = heapq.heappop(ready)
        order.append(i)
        for c in consumers[i]:
            waiting[c] -= 1
            if waiting[c] == 0:
                heapq.heappush(ready, (node_hash[c], c))
    if len(order) != len(graph.node):
        raise ValueError("the graph has a cycle")
    nodes = [graph.node[i] for i in order]
    initializers = {t.name: t for t in graph.initializer}
    used = []
    for n in nodes:
        for x in n.input:
            if x in initializers and x not in used:
                used.append(x)
    # Initializers that only a merged twin read are dropped with it.
    # Every name but the graph's inputs and outputs is replaced by one made from the canonical order:
    # tf2onnx numbers the names it makes by run, and where it merges twins it keeps either one's name.
    fixed = {v.name for v in graph.input} | {v.name for v in graph.output}
    rename = {x: x for x in fixed}
    rename[""] = ""
    for k, x in enumerate(used):
        rename[x] = f"const_{k}"
    for i, n in enumerate(nodes):
        n.name = f"{n.op_type.lower()}_{i}"
        for k, x in enumerate(n.output):
            if x not in fixed:
                rename[x] = n.name if k == 0 else f"{n.name}:{k}"
    if len(set(rename.values())) != len(rename):
        raise ValueError("canonical names collide with the graph's input or output names")
    for n in nodes:
        for k, x in enumerate(n.input):
            n.input[k] = rename[x]
        for k, x in enumerate(n.output):
            n.output[k] = rename[x]
    inits = [initializers[x] for x in used]
    for t in inits:
        t.name = rename[t.name]
    del graph.value_info[:]
    del graph.node[:]
    graph.node.extend(nodes)
    del graph.initializer[:]
    graph.initializer.extend(inits)
    return out
