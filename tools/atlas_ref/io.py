"""Load a built model (``model.json`` + its safetensors files) into float64 numpy arrays."""
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from safetensors.numpy import load_file


@dataclass(frozen=True)
class Model:
    """A loaded model: ``meta`` is model.json; ``t`` maps tensor name -> numpy array
    (floating tensors promoted to float64 so the reference is not limited by float32; the F16 tensors
    of format version 2 are promoted exactly, to the same values the viewer widens them to)."""

    meta: dict
    t: dict

    @property
    def parents(self):
        return self.t["skeleton.parents"].astype(np.int64)

    @property
    def joint_names(self):
        return [j["name"] for j in self.meta["joints"]]


def load_model(directory):
    directory = Path(directory)
    meta = json.loads((directory / "model.json").read_text())
    files = {}
    tensors = {}
    for name, where in meta["tensors"].items():
        if where["file"] not in files:
            files[where["file"]] = load_file(str(directory / where["file"]))
        array = files[where["file"]][name]
        if list(array.shape) != where["shape"] or str(array.dtype) != _NUMPY_DTYPE[where["dtype"]]:
            raise ValueError(f"{where['file']}: tensor {name} is {array.dtype}{list(array.shape)}, "
                             f"model.json says {where['dtype']}{where['shape']}")
        tensors[name] = array.astype(np.float64) if array.dtype.kind == "f" else array
    return Model(meta, tensors)


_NUMPY_DTYPE = {"F32": "float32", "F16": "float16", "I32": "int32", "U32": "uint32", "U16": "uint16"}
