"""The tables of docs/perception.md, written from the manifest between two markers."""

from pathlib import Path

BEGIN = "<!-- perception tables: written by tools.perception.convert from manifest.json -->"
END = "<!-- end of perception tables -->"


def _table(header: list[str], right: list[bool], rows: list[list[str]]) -> list[str]:
    """A Markdown table padded as the repository's formatter (biome) pads it."""
    widths = [max(len(r[k]) for r in [header, *rows]) for k in range(len(header))]
    widths = [max(w, 3) for w in widths]

    def line(cells: list[str]) -> str:
        return "| " + " | ".join(c.rjust(w) if r else c.ljust(w) for c, w, r in zip(cells, widths, right)) + " |"

    rule = "| " + " | ".join("-" * (w - 1) + ":" if r else "-" * w for w, r in zip(widths, right)) + " |"
    return [line(header), rule, *(line(r) for r in rows)]


def _shape(shape: list[int]) -> str:
    return "[" + ",".join(str(d) for d in shape) + "]"


def render(manifest: dict) -> str:
    """Markdown: the files, then each output's agreement with TFLite."""
    files = []
    for e in manifest["models"].values():
        i = e["inputs"][0]
        lo, hi = e["input_range"]
        files.append([f"`{e['file']}`", f"{e['bytes']:,}", f"{e['gzip_bytes']:,}",
                      f"`{i['name']}` {_shape(i['shape'])}, [{lo:g}, {hi:g}]", f"`{e['source']['package']}`",
                      e["source"]["fix"] or "—"])
    total = manifest["total_bytes"]
    gz = sum(e["gzip_bytes"] for e in manifest["models"].values())
    files.append(["**total**", f"**{total:,}** ({total / 2**20:.1f} MiB)", f"**{gz:,}** ({gz / 2**20:.1f} MiB)", "", "", ""])
    outputs = []
    for name, e in manifest["models"].items():
        for o in e["outputs"]:
            d = o["max_abs_diff"]
            outputs.append([name, f"`{o['name']}`", _shape(o["shape"]), f"{d['images']:.2e}", f"{d['random']:.2e}",
                            f"{o['max_abs_tflite']:.3g}"])
            s = o.get("max_abs_diff_after_sigmoid")
            if s:
                outputs.append([name, f"`{o['name']}` after sigmoid", "", f"{s['images']:.2e}", f"{s['random']:.2e}", "1"])
    not_shipped = "; ".join(
        f"`{n}` ({e['package']}): tf2onnx leaves {', '.join(f'`{op}`' for op in e['nonstandard_ops'])}"
        for n, e in manifest["not_shipped"].items())
    return "\n".join([
        *_table(["File", "Bytes", "Gzip bytes", "Input (NHWC float32, range)", "Source package", "Fix before tf2onnx"],
                [False, True, True, False, False, False], files),
        "",
        "Each file: fp16 weights (exact: the TFLite weights are fp16), fp32 compute and I/O.",
        "",
        *_table(["Model", "Output", "Shape", "max abs diff, renders", "max abs diff, random", "max abs TFLite value"],
                [False, False, False, True, True, True], outputs),
        "",
        f"Not converted: {not_shipped}.",
    ])


def write_tables(doc: Path, manifest: dict) -> None:
    """Replace the text between the markers of `doc` with the tables."""
    text = doc.read_text()
    if text.count(BEGIN) != 1 or text.count(END) != 1:
        raise ValueError(f"{doc}: expected the markers {BEGIN!r} and {END!r} once each")
    head, rest = text.split(BEGIN)
    _, tail = rest.split(END)
    doc.write_text(f"{head}{BEGIN}\n\n{render(manifest)}\n\n{END}{tail}")
