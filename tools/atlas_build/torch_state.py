"""Read a small PyTorch ``.pth`` state dict without importing torch.

anny ships its WHO-calibrated phenotype distribution as two tiny torch zip archives
(``shape_calibration/{boys,girls}.pth``). Installing torch (GBs of wheels) for ~1 KB of
anchors is not worth it, so this module unpickles the archive's ``data.pkl`` with stand-ins
for the two torch callables it references and reads the raw little-endian storages.
"""
import pickle
import zipfile

import numpy as np

_DTYPES = {
    "DoubleStorage": np.float64,
    "FloatStorage": np.float32,
    "LongStorage": np.int64,
    "IntStorage": np.int32,
}


class _StorageType:
    def __init__(self, name):
        self.name = name


def _rebuild_tensor_v2(storage, offset, size, stride, *_unused):
    """Mirror of torch._utils._rebuild_tensor_v2 for contiguous numpy storages."""
    itemsize = storage.itemsize
    return np.lib.stride_tricks.as_strided(
        storage[offset:], shape=tuple(size), strides=tuple(s * itemsize for s in stride)
    ).copy()


class _Unpickler(pickle.Unpickler):
    def __init__(self, file, archive, prefix):
        super().__init__(file)
        self._archive = archive
        self._prefix = prefix

    def find_class(self, module, name):
        if module == "torch._utils" and name == "_rebuild_tensor_v2":
            return _rebuild_tensor_v2
        if module == "torch" and name in _DTYPES:
            return _StorageType(name)
        if module == "collections" and name == "OrderedDict":
            import collections

            return collections.OrderedDict
        raise pickle.UnpicklingError(f"unsupported object in state dict: {module}.{name}")

    def persistent_load(self, pid):
        _tag, storage_type, key, _location, _numel = pid
        raw = self._archive.read(f"{self._prefix}/data/{key}")
        return np.frombuffer(raw, dtype=np.dtype(_DTYPES[storage_type.name]).newbyteorder("<"))


def load_state_dict(path):
    """Return the nested dict of numpy arrays stored in a torch zip archive at ``path``."""
    with zipfile.ZipFile(path) as archive:
        pkl = next(n for n in archive.namelist() if n.endswith("/data.pkl"))
        prefix = pkl[: -len("/data.pkl")]
        byteorder = archive.read(f"{prefix}/byteorder").decode().strip()
        if byteorder != "little":
            raise ValueError(f"{path}: unsupported byte order {byteorder!r}")
        with archive.open(pkl) as f:
            return _Unpickler(f, archive, prefix).load()
