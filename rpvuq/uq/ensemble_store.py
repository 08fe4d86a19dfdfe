"""The on-disk store of an ensemble: every sample's outputs in one Zarr array, batch by batch.

A store is a directory:

- ``outputs.zarr``: a Zarr (v3) group with the array ``y`` (sample, *output dims) of float64
  (NaN where a sample failed or is not evaluated yet), chunked one batch per chunk along
  ``sample`` (a batch writes its own chunks only), and the output coordinates; its attributes
  hold the run's ``n_samples``, ``batch_size``, ``seed`` (-1 for None), ``batched`` and the output
  layout (dims, shape, coordinates, name, units, long_name);
- ``batches/batch_<start>_<stop>.json``: one small file per finished batch (the checksum of its
  input rows and each sample's error text), written atomically (a temporary file renamed) *after*
  the batch's values: a batch whose writing was interrupted has no file and is evaluated again.

Why Zarr rather than a NetCDF file per batch: one array over all samples is opened lazily as one
DataArray (:func:`open_outputs`, dask-backed) for analyses that need the histories after the
study, each batch writes into its own region without rewriting a file, and the per-batch marks
stay tiny. The store is written by the client only (the workers return their batches to it), so
it works with a cluster whose workers do not share the client's disk.
"""

import hashlib
import json
import os
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr

from rpvuq.errors import ConfigError
from rpvuq.uq.outputs import OutputLayout

__all__ = ["EnsembleStore", "open_outputs"]

_ARRAYS = "outputs.zarr"
_MARKS = "batches"


def _checksum(rows: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(rows, dtype=float).tobytes()).hexdigest()[:16]


def _coord_json(variable) -> dict:
    values = np.asarray(variable.values)
    kind = "str" if values.dtype.kind in "USO" else "float"
    data = values.astype(str if kind == "str" else float).tolist()
    return {"dims": list(variable.dims), "values": data, "kind": kind}


def _layout_json(layout: OutputLayout) -> dict:
    return {
        "dims": list(layout.dims),
        "shape": list(layout.shape),
        "coords": {k: _coord_json(v) for k, v in layout.coords.items()},
        "name": layout.name,
        "units": layout.units,
        "long_name": layout.long_name,
    }


def _layout_of(data: dict) -> OutputLayout:
    coords = {
        k: xr.Variable(
            tuple(c["dims"]), np.asarray(c["values"], str if c["kind"] == "str" else float)
        )
        for k, c in data["coords"].items()
    }
    return OutputLayout(
        tuple(data["dims"]),
        tuple(data["shape"]),
        coords,
        data["name"],
        data["units"],
        data["long_name"],
    )


def _atomic_json(path: Path, data) -> None:
    handle, name = tempfile.mkstemp(dir=path.parent, prefix=".tmp_", suffix=".json")
    try:
        with os.fdopen(handle, "w") as out:
            json.dump(data, out)
        os.replace(name, path)
    except BaseException:
        Path(name).unlink(missing_ok=True)
        raise


class EnsembleStore:
    """A store directory (module docstring) opened for one run.

    Parameters
    ----------
    path : path of a directory
        Created if absent.
    n_samples : int
    batch_size : int or None
        None: the stored run's, or ``default`` for a new store.
    seed : int or None
    batched : bool
    default : int, optional

    Raises
    ------
    ConfigError
        The store holds another run (other size, batch size, seed or kind of model).
    """

    def __init__(self, path, n_samples: int, batch_size, seed, batched: bool, default=None):
        import zarr

        self.path = Path(path)
        self.path.mkdir(parents=True, exist_ok=True)
        (self.path / _MARKS).mkdir(exist_ok=True)
        self._group = zarr.open_group(self.path / _ARRAYS, mode="a")
        want = {
            "n_samples": int(n_samples),
            "seed": -1 if seed is None else int(seed),
            "batched": int(batched),
        }
        attrs = dict(self._group.attrs)
        if "n_samples" in attrs:
            for key, value in want.items():
                if attrs[key] != value:
                    raise ConfigError(
                        f"store '{self.path}' holds a run with {key} = {attrs[key]!r}, this run "
                        f"{value!r}: use another store or remove it"
                    )
            if batch_size is not None and batch_size != attrs["batch_size"]:
                raise ConfigError(
                    f"batch_size = {batch_size}: the store '{self.path}' was written with "
                    f"batch_size = {attrs['batch_size']}; resume with that one (or None)"
                )
            batch_size = attrs["batch_size"]
        else:
            batch_size = batch_size or default
            if batch_size is None:
                raise ConfigError("batch_size: a new store needs one")
            self._group.attrs.update({**want, "batch_size": int(batch_size)})
        self.batch_size = int(batch_size)
        self.layout = _layout_of(attrs["layout"]) if "layout" in attrs else None

    def _mark(self, start: int, stop: int) -> Path:
        return self.path / _MARKS / f"batch_{start:08d}_{stop:08d}.json"

    def finished(self, start: int, stop: int, rows: np.ndarray) -> bool:
        """Whether the batch [start, stop) is in the store (its rows must be this run's)."""
        mark = self._mark(start, stop)
        if not mark.exists():
            return False
        if json.loads(mark.read_text())["checksum"] != _checksum(rows):
            raise ConfigError(f"store batch '{mark}' holds other inputs than this run's rows")
        return True

    def _create(self, layout: OutputLayout) -> None:
        n = int(self._group.attrs["n_samples"])
        self._group.create_array(
            "y",
            shape=(n, *layout.shape),
            chunks=(self.batch_size, *layout.shape),
            dtype="float64",
            fill_value=np.nan,
            dimension_names=("sample", *layout.dims),
        )
        self._group.attrs["layout"] = _layout_json(layout)
        self.layout = layout

    def write(self, start: int, values, layout, errors, rows: np.ndarray) -> None:
        """Store one batch: values (b, m) in its layout (None: every sample failed), its error
        texts, then its mark."""
        b = rows.shape[0]
        if layout is not None:
            if self.layout is None:
                self._create(layout)
            elif tuple(layout.shape) != tuple(self.layout.shape):
                raise ConfigError(
                    f"batch {start}: outputs of shape {layout.shape}, the store's are "
                    f"{self.layout.shape}"
                )
            self._group["y"][start : start + b] = np.asarray(values).reshape(b, *layout.shape)
        _atomic_json(
            self._mark(start, start + b),
            {"checksum": _checksum(rows), "errors": list(errors), "all_failed": layout is None},
        )

    def read(self, start: int, stop: int) -> dict:
        """One finished batch: ``values`` (b, m) or None, ``layout``, ``errors``."""
        mark = json.loads(self._mark(start, stop).read_text())
        if mark["all_failed"] or self.layout is None:
            return {"start": start, "values": None, "layout": None, "errors": mark["errors"]}
        values = np.asarray(self._group["y"][start:stop]).reshape(stop - start, -1)
        return {"start": start, "values": values, "layout": self.layout, "errors": mark["errors"]}


def open_outputs(path) -> xr.DataArray:
    """The outputs of a store as a lazy (dask-backed) DataArray (sample, *output dims), NaN
    where a sample failed or was not evaluated."""
    import dask.array as da
    import zarr

    group = zarr.open_group(Path(path) / _ARRAYS, mode="r")
    attrs = dict(group.attrs)
    if "layout" not in attrs:
        raise ConfigError(f"store '{path}' holds no outputs yet")
    layout = _layout_of(attrs["layout"])
    data = da.from_zarr(group["y"])
    coords = {"sample": np.arange(data.shape[0]), **layout.coords}
    return xr.DataArray(
        data,
        dims=("sample", *layout.dims),
        coords=coords,
        name=layout.name,
        attrs={"units": layout.units, "long_name": layout.long_name},
    )
