"""The tables of docs/perception.md, written from the manifest between two markers."""

from pathlib import Path

BEGIN = "<!-- perception tables: written by tools.perception.convert from manifest.json -->"
END = "<!-- end of perception tables -->"


def _shape(shape: list[int]) -> str:
    return "[" + ",".join(str(d) for d in shape) + "]"


def render(manifest: dict) -> str:
    """Markdown: the files, then each output's agreement with TFLite."""
    lines = [
        "| File | Bytes | Gzip bytes | Input (NHWC float32, range) | Source package | Fix before tf2onnx |",
        "|---|---:|---:|---|---|---|",
    ]
    for e in manifest["models"].values():
        i = e["inputs"][0]
        lo, hi = e["input_range"]
        lines.append(
            f"| `{e['file']}` | {e['bytes']:,} | {e['gzip_bytes']:,} | `{i['name']}` {_shape(i['shape'])}, [{lo:g}, {hi:g}] "
            f"| `{e['source']['package']}` | {e['source']['fix'] or '—'} |"
        )
    total = manifest["total_bytes"]
    gz = sum(e["gzip_bytes"] for e in manifest["models"].values())
    lines.append(f"| **total** | **{total:,}** ({total / 2**20:.1f} MiB) | **{gz:,}** ({gz / 2**20:.1f} MiB) | | | |")
    lines += [
        "",
        "Each file: fp16 weights (exact: the TFLite weights are fp16), fp32 compute and I/O.",
        "",
        "| Model | Output | Shape | max abs diff, renders | max abs diff, random | max abs TFLite value |",
        "|---|---|---|---:|---:|---:|",
    ]
    for name, e in manifest["models"].items():
        for o in e["outputs"]:
            d = o["max_abs_diff"]
            row = f"| {name} | `{o['name']}` | {_shape(o['shape'])} | {d['images']:.2e} | {d['random']:.2e} | {o['max_abs_tflite']:.3g} |"
            lines.append(row)
            s = o.get("max_abs_diff_after_sigmoid")
            if s:
                lines.append(f"| {name} | `{o['name']}` after sigmoid | | {s['images']:.2e} | {s['random']:.2e} | 1 |")
    lines += ["", "Not converted: " + "; ".join(
        f"`{n}` ({e['package']}): tf2onnx leaves {', '.join(f'`{op}`' for op in e['nonstandard_ops'])}"
        for n, e in manifest["not_shipped"].items()) + "."]
    return "\n".join(lines)


def write_tables(doc: Path, manifest: dict) -> None:
    """Replace the text between the markers of `doc` with the tables."""
    text = doc.read_text()
    if text.count(BEGIN) != 1 or text.count(END) != 1:
        raise ValueError(f"{doc}: expected the markers {BEGIN!r} and {END!r} once each")
    head, rest = text.split(BEGIN)
    _, tail = rest.split(END)
    doc.write_text(f"{head}{BEGIN}\n\n{render(manifest)}\n\n{END}{tail}")
