"""Result datasets on disk: atomic NetCDF writing, reading, and the modes Dataset.

Every data variable rpvuq writes carries ``units`` and ``long_name`` attrs; :func:`write_dataset`
refuses a Dataset that breaks this rule. Writing goes to a temporary file in the target's
directory that replaces the target only once complete (``os.replace``), so a failed write never
leaves a half-written file and never clobbers an existing one.

:func:`modes_dataset` turns a modal basis (:class:`rpvuq.fe.modal.ModalBasis`) into the labelled
modes Dataset with dimensions ``mode`` (mode number, from 1), ``dof`` (labels ``"n12.uz"``:
node 12, dof uz) and ``direction`` (``ux .. rz``).
"""

import errno
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import xarray as xr

from rpvuq.errors import ConfigError
from rpvuq.fe.dofs import DOF_NAMES, DOFS_PER_NODE
from rpvuq.files import check_file_name, check_output_path, write_atomically

__all__ = ["ENGINE", "check_output_path", "modes_dataset", "read_dataset", "write_dataset"]

#: The NetCDF engine used for reading and writing.
ENGINE = "h5netcdf"
_REQUIRED_ATTRS = ("units", "long_name")


def _missing_attrs(ds: xr.Dataset) -> list[str]:
    """Data variables lacking a non-empty string ``units`` or ``long_name``, as messages."""
    problems = []
    for name, variable in ds.data_vars.items():
        lacking = [
            attr
            for attr in _REQUIRED_ATTRS
            if not isinstance(variable.attrs.get(attr), str) or not variable.attrs[attr].strip()
        ]
        if lacking:
            problems.append(f"{name!s} lacks {' and '.join(lacking)}")
    return problems


def write_dataset(ds: xr.Dataset, path: str | Path, *, overwrite: bool = False) -> Path:
    """Write ``ds`` to NetCDF-4 (engine h5netcdf) at ``path``, atomically.

    The Dataset is encoded in memory, written to a hidden temporary file in the same directory
    (after a check of the free space), flushed to disk and then moved over ``path`` with
    ``os.replace``; a result therefore needs its file's size in memory once more. If anything
    fails or the process is interrupted (an exception, KeyboardInterrupt, or a signal the caller
    turns into one), the temporary file is removed and an existing file at ``path`` is left
    untouched.

    Parameters
    ----------
    ds : xarray.Dataset
        Every data variable must carry non-empty string attrs ``units`` and ``long_name``.
    path : str or Path
        Target file (see :func:`check_output_path`).
    overwrite : bool
        Whether an existing regular file at ``path`` may be replaced (default False).

    Returns
    -------
    Path
        The written file.

    Raises
    ------
    ConfigError
        If ``ds`` is not a Dataset, a data variable lacks ``units``/``long_name``, the path is
        refused by :func:`check_output_path`, or the operating system refuses the write (a full
        disk included). Errors xarray raises while encoding the data propagate unchanged (after
        the clean-up).
    """
    if not isinstance(ds, xr.Dataset):
        raise ConfigError(f"ds = {type(ds).__name__}: expected an xarray.Dataset")
    problems = _missing_attrs(ds)
    if problems:
        raise ConfigError(
            "ds: every data variable needs 'units' and 'long_name' attrs: " + "; ".join(problems)
        )

    def write(temporary: Path) -> None:
        # Encoded in memory first: HDF5 never writes to the disk itself, so a full disk meets
        # the plain write below (an OSError, hence one ConfigError) instead of failing inside
        # HDF5, whose half-closed objects then crash the interpreter (a segmentation fault).
        data = ds.to_netcdf(engine=ENGINE)
        _check_free_space(temporary, len(data))
        with temporary.open("xb") as stream:
            stream.write(data)
            stream.flush()
            os.fsync(stream.fileno())

    return write_atomically(path, write, overwrite=overwrite)


def _check_free_space(path: Path, size: int) -> None:
    """Refuse a write of ``size`` bytes into ``path``'s folder when the file system has less
    room for it (what an unprivileged process may use)."""
    try:
        info = os.statvfs(path.parent)
    except OSError:  # no statvfs there: the write itself will tell
        return
    free = info.f_bavail * info.f_frsize
    if size > free:
        raise OSError(errno.ENOSPC, f"No space left on device (the result needs {size:,} "
                      f"bytes, {free:,} are free)")  # fmt: skip


def read_dataset(path: str | Path) -> xr.Dataset:
    """Read a NetCDF file written by :func:`write_dataset` fully into memory and close it.

    Raises
    ------
    ConfigError
        If the file does not exist or is not a readable NetCDF-4/HDF5 file.
    """
    path = check_file_name(path)
    if not path.is_file():
        raise ConfigError(f"path = '{path}': file not found (or not a regular file)")
    try:
        with xr.open_dataset(path, engine=ENGINE) as ds:
            return ds.load()
    except OSError as exc:
        raise ConfigError(f"path = '{path}': not a readable NetCDF-4 file: {exc}") from exc


def _dof_coordinates(n_dof: int, node_coordinates) -> dict[str, tuple]:
    nodes = np.arange(n_dof) // DOFS_PER_NODE
    components = np.array(DOF_NAMES)[np.arange(n_dof) % DOFS_PER_NODE]
    labels = np.array(
        [f"n{node}.{component}" for node, component in zip(nodes, components, strict=True)]
    )
    coords = {
        "dof": ("dof", labels, {"long_name": "degree of freedom (node.component)", "units": "1"}),
        "node": ("dof", nodes, {"long_name": "node number", "units": "1"}),
        "component": ("dof", components, {"long_name": "dof component", "units": "1"}),
    }
    if node_coordinates is not None:
        points = np.asarray(node_coordinates, dtype=float)
        if points.shape != (n_dof // DOFS_PER_NODE, 3) or not np.all(np.isfinite(points)):
            raise ConfigError(
                f"node_coordinates has shape {points.shape}: expected finite values of shape "
                f"({n_dof // DOFS_PER_NODE}, 3) (one row per node of the basis)"
            )
        for axis, name in enumerate("xyz"):
            coords[name] = (
                "dof",
                points[nodes, axis],
                {"long_name": f"{name} coordinate of the dof's node", "units": "m"},
            )
    return coords


def modes_dataset(
    basis, *, node_coordinates=None, attrs: Mapping[str, str | float | int] | None = None
) -> xr.Dataset:
    """Labelled Dataset of a modal basis.

    Parameters
    ----------
    basis : rpvuq.fe.modal.ModalBasis
        Needs ``frequency_hz (m,)`` [Hz], ``omega (m,)`` [rad/s], ``shapes (n_dof, m)``
        (mass-normalised, full dof space, n_dof a multiple of 6), ``is_rigid (m,)``,
        ``effective_mass (m, 6)`` and ``participation (m, 6)``.
    node_coordinates : array_like, shape (n_dof / 6, 3), optional
        Node positions [m]; adds coordinates ``x``, ``y``, ``z`` along ``dof``.
    attrs : Mapping, optional
        Global attrs of the Dataset (e.g. a title).

    Returns
    -------
    xarray.Dataset
        Dimensions ``mode`` (1..m), ``dof`` (labels ``"n<node>.<component>"``, with coordinates
        ``node`` and ``component``) and ``direction`` (``ux .. rz``); variables
        ``frequency_hz(mode)`` [Hz], ``angular_frequency(mode)`` [rad/s],
        ``mode_shape(mode, dof)`` (mass-normalised), ``effective_mass(mode, direction)``,
        ``participation_factor(mode, direction)`` and ``is_rigid(mode)``, each with ``units`` and
        ``long_name``.
    """
    try:
        frequency = np.asarray(basis.frequency_hz, dtype=float)
        omega = np.asarray(basis.omega, dtype=float)
        shapes = np.asarray(basis.shapes, dtype=float)
        rigid = np.asarray(basis.is_rigid, dtype=bool)
        effective = np.asarray(basis.effective_mass, dtype=float)
        participation = np.asarray(basis.participation, dtype=float)
    except AttributeError as exc:
        raise ConfigError(f"basis: expected a ModalBasis, {exc}") from None
    m = frequency.shape[0] if frequency.ndim == 1 else -1
    if (
        m < 0
        or omega.shape != (m,)
        or rigid.shape != (m,)
        or shapes.ndim != 2
        or shapes.shape[1] != m
        or shapes.shape[0] % DOFS_PER_NODE
        or effective.shape != (m, DOFS_PER_NODE)
        or participation.shape != (m, DOFS_PER_NODE)
    ):
        raise ConfigError(
            f"basis: inconsistent shapes frequency_hz {frequency.shape}, omega {omega.shape}, "
            f"shapes {shapes.shape}, is_rigid {rigid.shape}, effective_mass {effective.shape}, "
            f"participation {participation.shape}: expected (m,), (m,), (n_dof, m) with n_dof a "
            "multiple of 6, (m,), (m, 6), (m, 6)"
        )
    n_dof = shapes.shape[0]
    translation, rotation = "(ux, uy, uz)", "(rx, ry, rz)"
    data_vars = {
        "frequency_hz": (
            "mode",
            frequency,
            {"long_name": "natural frequency", "units": "Hz"},
        ),
        "angular_frequency": (
            "mode",
            omega,
            {"long_name": "natural angular frequency", "units": "rad/s"},
        ),
        "mode_shape": (
            ("mode", "dof"),
            shapes.T,
            {
                "long_name": "mass-normalised mode shape",
                "units": f"kg-1/2 {translation}; rad m-1 kg-1/2 {rotation}",
            },
        ),
        "effective_mass": (
            ("mode", "direction"),
            effective,
            {
                "long_name": "modal effective mass (rotations about the origin)",
                "units": f"kg {translation}; kg m2 {rotation}",
            },
        ),
        "participation_factor": (
            ("mode", "direction"),
            participation,
            {
                "long_name": "modal participation factor (rotations about the origin)",
                "units": f"kg1/2 {translation}; kg1/2 m {rotation}",
            },
        ),
        "is_rigid": ("mode", rigid, {"long_name": "rigid-body mode", "units": "1"}),
    }
    coords = {
        "mode": ("mode", np.arange(1, m + 1), {"long_name": "mode number", "units": "1"}),
        "direction": (
            "direction",
            np.array(DOF_NAMES),
            {"long_name": "direction of excitation", "units": "1"},
        ),
        **_dof_coordinates(n_dof, node_coordinates),
    }
    return xr.Dataset(data_vars, coords=coords, attrs=dict(attrs or {}))
