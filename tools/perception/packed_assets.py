"""Files inside an Emscripten packed-assets bundle (`X_packed_assets.data`), located by the file table
that its loader (`X_packed_assets_loader.js`) passes to `loadPackage({"files": [...]})`."""

import json
import re

_LOAD_PACKAGE = re.compile(r"loadPackage\((\{\"files\".*?\})\);", re.S)


def packed_file_table(loader_js: str) -> list[dict]:
    """The loader's file table: [{"filename", "start", "end"}] with byte offsets into the .data file."""
    found = _LOAD_PACKAGE.findall(loader_js)
    if len(found) != 1:
        raise ValueError(f"expected one loadPackage({{\"files\": ...}}) call in the loader, found {len(found)}")
    table = json.loads(found[0])["files"]
    for entry in table:
        if not (isinstance(entry.get("start"), int) and isinstance(entry.get("end"), int)):
            raise ValueError(f"loader entry without integer offsets: {entry}")
        if not 0 <= entry["start"] <= entry["end"]:
            raise ValueError(f"loader entry with bad offsets: {entry}")
    return table


def read_packed_file(loader_js: str, data: bytes, filename: str) -> bytes:
    """The bytes of `filename` (as the loader names it, e.g. /third_party/.../x.tflite) in `data`."""
    table = packed_file_table(loader_js)
    if table and max(e["end"] for e in table) != len(data):
        raise ValueError(f"the loader's table ends at {max(e['end'] for e in table)}, the .data has {len(data)} bytes")
    for entry in table:
        if entry["filename"] == filename:
            return data[entry["start"] : entry["end"]]
    raise KeyError(f"{filename} is not in the packed assets ({[e['filename'] for e in table]})")
