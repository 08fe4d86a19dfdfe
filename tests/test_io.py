"""Tests of rpvuq.io: atomic NetCDF writing, reading, and the modes Dataset.

The reference for writing is the Dataset itself: what is read back must be identical
(``xarray.testing.assert_identical``, exact). Atomicity is checked by failing writes over an
existing file, whose bytes must survive unchanged, with no temporary file left behind.
"""

import os
import stat
from types import SimpleNamespace

import h5py
import numpy as np
import pytest
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import rpvuq.io
from rpvuq.errors import ConfigError
from rpvuq.io import check_output_path, modes_dataset, read_dataset, write_dataset


def sample_dataset() -> xr.Dataset:
    time = np.linspace(0.0, 1.0, 11)
    return xr.Dataset(
        {
            "midspan_deflection": (
                "time",
                -1e-3 * np.sin(np.pi * time),
                {"units": "m", "long_name": "mid-span deflection, up positive"},
            ),
            "contact_force": (
                ("vehicle", "time"),
                np.vstack([np.full(11, 1e4), np.linspace(0.0, 2e4, 11)]),
                {"units": "N", "long_name": "contact force"},
            ),
            "on_beam": (
                ("vehicle", "time"),
                np.tile(time <= 0.5, (2, 1)),
                {"units": "1", "long_name": "vehicle on the beam"},
            ),
        },
        coords={
            "time": ("time", time, {"units": "s", "long_name": "time"}),
            "vehicle": ("vehicle", np.array(["front", "rear"]), {"long_name": "vehicle"}),
        },
        attrs={"case_name": "sample", "speed": 40.0},
    )


def leftovers(directory) -> list:
    return sorted(path.name for path in directory.iterdir() if path.name.endswith(".tmp"))


def test_round_trip_is_identical(tmp_path):
    ds = sample_dataset()
    path = write_dataset(ds, tmp_path / "out.nc")
    assert path == tmp_path / "out.nc"
    xr.testing.assert_identical(read_dataset(path), ds)
    assert leftovers(tmp_path) == []


def test_write_replaces_an_existing_file_only_when_asked(tmp_path):
    path = tmp_path / "out.nc"
    write_dataset(sample_dataset(), path)
    second = sample_dataset().assign_attrs(case_name="second")
    with pytest.raises(ConfigError, match="exists; pass overwrite=True"):
        write_dataset(second, path)
    xr.testing.assert_identical(read_dataset(path), sample_dataset())
    write_dataset(second, path, overwrite=True)
    xr.testing.assert_identical(read_dataset(path), second)


def test_outputs_that_are_never_replaced(tmp_path):
    """A read-only result (no write bit: refused even for root), a non-regular file (FIFO, link
    to a device, directory), an input of the run and unusable names are refused before anything
    is written; the files are left as they were."""
    ro = write_dataset(sample_dataset(), tmp_path / "ro.nc")
    ro.chmod(0o444)
    fifo = tmp_path / "fifo.nc"
    os.mkfifo(fifo)
    device = tmp_path / "device.nc"
    device.symlink_to("/dev/null")
    case = tmp_path / "case.toml"
    case.write_text("[case]\n")
    cases = [
        (ro, "read-only"),
        (fifo, "not a regular file"),
        (device, "not a regular file"),
        (tmp_path, "is a directory"),
    ]
    for path, message in cases:
        with pytest.raises(ConfigError, match=message):
            write_dataset(sample_dataset(), path, overwrite=True)
    with pytest.raises(ConfigError, match="is an input of the run"):
        check_output_path(case, overwrite=True, inputs=[case])
    assert case.read_text() == "[case]\n" and stat.S_ISFIFO(os.stat(fifo).st_mode)
    for name in ("a\0b.nc", "x" * 256 + ".nc"):
        with pytest.raises(ConfigError, match=r"NUL|too long"):
            check_output_path(tmp_path / name)


def test_read_closes_the_file(tmp_path):
    """HDF5 refuses to truncate a file that is still open in this process."""
    path = write_dataset(sample_dataset(), tmp_path / "out.nc")
    ds = read_dataset(path)
    with h5py.File(path, "w"):
        pass
    assert float(ds["contact_force"].sum()) == pytest.approx(11 * 1e4 + 11 * 1e4)


def test_failed_encoding_leaves_the_existing_file_untouched(tmp_path):
    path = write_dataset(sample_dataset(), tmp_path / "out.nc")
    before = path.read_bytes()
    bad = sample_dataset().assign(
        mixed=("vehicle", np.array([1, "a"], dtype=object), {"units": "1", "long_name": "mixed"})
    )
    with pytest.raises(ValueError, match="mixed"):
        write_dataset(bad, path, overwrite=True)
    assert path.read_bytes() == before
    assert leftovers(tmp_path) == []
    xr.testing.assert_identical(read_dataset(path), sample_dataset())


def test_failure_after_the_data_is_written_leaves_the_existing_file_untouched(
    tmp_path, monkeypatch
):
    """A failing flush (the temporary file exists and is complete) must not reach the target."""
    path = write_dataset(sample_dataset(), tmp_path / "out.nc")
    before = path.read_bytes()
    seen = []

    def failing_fsync(descriptor):
        seen.append(leftovers(tmp_path))
        raise OSError(5, "Input/output error")

    monkeypatch.setattr(rpvuq.io.os, "fsync", failing_fsync)
    with pytest.raises(ConfigError, match=r"cannot write.*Input/output error"):
        write_dataset(sample_dataset().assign_attrs(case_name="other"), path, overwrite=True)
    assert len(seen) == 1 and len(seen[0]) == 1  # the temporary file was there during the write
    assert path.read_bytes() == before
    assert leftovers(tmp_path) == []


def test_a_result_larger_than_the_free_space_is_refused_before_a_byte_is_written(
    tmp_path, monkeypatch
):
    """The encoded size against ``statvfs``: one ConfigError naming both figures, the earlier
    result intact, no temporary file (HDF5 never writes to the disk itself)."""
    path = write_dataset(sample_dataset(), tmp_path / "out.nc")
    before = path.read_bytes()
    size = len(sample_dataset().assign_attrs(case_name="other").to_netcdf(engine=rpvuq.io.ENGINE))
    full = SimpleNamespace(f_bavail=1, f_frsize=4096)
    monkeypatch.setattr(rpvuq.io.os, "statvfs", lambda directory: full)
    with pytest.raises(ConfigError) as info:
        write_dataset(sample_dataset().assign_attrs(case_name="other"), path, overwrite=True)
    assert str(info.value) == (
        f"path = '{path}': cannot write: No space left on device (the result needs {size:,} "
        "bytes, 4,096 are free)"
    )
    assert path.read_bytes() == before and leftovers(tmp_path) == []


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full (Linux)")
def test_a_disk_that_fills_during_the_write_is_one_error(tmp_path, monkeypatch):
    """The temporary file's bytes go to /dev/full (every write: ENOSPC), as on a disk that
    fills after the free-space check: a ConfigError, the temporary file removed, the earlier
    result intact (the interpreter goes on: no crash in HDF5's clean-up)."""
    path = write_dataset(sample_dataset(), tmp_path / "out.nc")
    before = path.read_bytes()
    real_open = rpvuq.io.Path.open

    def open_full(self, mode="r", *args, **kwargs):
        if mode == "xb":
            real_open(self, mode).close()  # the temporary file exists, as on a real disk
            return open("/dev/full", "wb")
        return real_open(self, mode, *args, **kwargs)

    monkeypatch.setattr(rpvuq.io.Path, "open", open_full)
    with pytest.raises(ConfigError, match=r"cannot write: No space left on device$"):
        write_dataset(sample_dataset().assign_attrs(case_name="other"), path, overwrite=True)
    assert path.read_bytes() == before and leftovers(tmp_path) == []


def test_failed_first_write_leaves_nothing(tmp_path):
    bad = sample_dataset().assign_attrs(flag={"not": "encodable"})
    with pytest.raises(TypeError):
        write_dataset(bad, tmp_path / "new.nc")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("attrs", "expected"),
    [
        ({"long_name": "deflection"}, "midspan_deflection lacks units"),
        ({"units": "m"}, "midspan_deflection lacks long_name"),
        ({}, "midspan_deflection lacks units and long_name"),
        ({"units": "m", "long_name": "  "}, "lacks long_name"),
        ({"units": 1.0, "long_name": "deflection"}, "lacks units"),
    ],
)
def test_variables_without_units_or_long_name_are_refused(tmp_path, attrs, expected):
    ds = sample_dataset()
    ds["midspan_deflection"].attrs = attrs
    with pytest.raises(ConfigError, match=expected):
        write_dataset(ds, tmp_path / "out.nc")
    assert list(tmp_path.iterdir()) == []


def test_bad_paths_and_arguments(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        write_dataset(sample_dataset(), tmp_path / "missing" / "out.nc")
    with pytest.raises(ConfigError, match="is a directory"):
        write_dataset(sample_dataset(), tmp_path)
    with pytest.raises(ConfigError, match=r"expected an xarray\.Dataset"):
        write_dataset(sample_dataset()["midspan_deflection"], tmp_path / "out.nc")
    with pytest.raises(ConfigError, match="file not found"):
        read_dataset(tmp_path / "absent.nc")
    (tmp_path / "text.nc").write_text("not netcdf")
    with pytest.raises(ConfigError, match="not a readable NetCDF-4 file"):
        read_dataset(tmp_path / "text.nc")
    with pytest.raises(ConfigError, match="non-empty file path"):
        check_output_path("")


@settings(max_examples=15, deadline=None)
@given(
    values=arrays(np.float64, st.integers(1, 20)),
    label=st.text(st.characters(codec="utf-8", exclude_characters="\x00"), max_size=20),
)
def test_round_trip_property(tmp_path_factory, values, label):
    """Any float64 data (nan, ±inf, subnormals) and any text attr survive a write/read."""
    directory = tmp_path_factory.mktemp("prop")
    ds = xr.Dataset(
        {"y": ("time", values, {"units": "m", "long_name": "y", "label": label})},
        coords={"time": ("time", np.arange(values.size) * 0.1, {"units": "s"})},
    )
    xr.testing.assert_identical(read_dataset(write_dataset(ds, directory / "p.nc")), ds)


# --------------------------------------------------------------------------------------------
# the modes Dataset


def toy_basis(n_nodes: int = 3, n_modes: int = 4, seed: int = 0) -> SimpleNamespace:
    rng = np.random.default_rng(seed)
    frequency = np.concatenate([[0.0], np.sort(rng.uniform(1.0, 50.0, n_modes - 1))])
    return SimpleNamespace(
        frequency_hz=frequency,
        omega=2 * np.pi * frequency,
        shapes=rng.normal(size=(6 * n_nodes, n_modes)),
        is_rigid=frequency == 0.0,
        effective_mass=rng.uniform(0.0, 10.0, (n_modes, 6)),
        participation=rng.normal(size=(n_modes, 6)),
    )


def test_modes_dataset_labels_and_values():
    basis = toy_basis()
    nodes = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.5, 0.0]])
    ds = modes_dataset(basis, node_coordinates=nodes, attrs={"title": "toy"})
    assert ds.sizes == {"mode": 4, "dof": 18, "direction": 6}
    np.testing.assert_array_equal(ds["mode"], [1, 2, 3, 4])
    assert list(ds["direction"].values) == ["ux", "uy", "uz", "rx", "ry", "rz"]
    assert ds["dof"].values[6 * 2 + 2] == "n2.uz"
    # global dof index 6 * node + local: node 1, ry (local 4) is row 10 of the shapes
    np.testing.assert_array_equal(ds["mode_shape"].sel(dof="n1.ry"), basis.shapes[10])
    np.testing.assert_array_equal(ds["mode_shape"].sel(mode=3), basis.shapes[:, 2])
    np.testing.assert_array_equal(
        ds["effective_mass"].sel(direction="uz"), basis.effective_mass[:, 2]
    )
    np.testing.assert_array_equal(ds["frequency_hz"], basis.frequency_hz)
    np.testing.assert_array_equal(ds["is_rigid"], [True, False, False, False])
    assert float(ds["y"].sel(dof="n2.rx")) == 0.5 and float(ds["x"].sel(dof="n2.ux")) == 2.0
    assert int(ds["node"].sel(dof="n2.rz")) == 2 and str(ds["component"][3].values) == "rx"
    for variable in ds.data_vars.values():
        assert variable.attrs["units"] and variable.attrs["long_name"]
    assert ds.attrs == {"title": "toy"}


def test_modes_dataset_round_trips(tmp_path):
    ds = modes_dataset(toy_basis(), node_coordinates=np.zeros((3, 3)))
    xr.testing.assert_identical(read_dataset(write_dataset(ds, tmp_path / "modes.nc")), ds)


def test_modes_dataset_of_a_real_beam_basis_matches_the_analytic_frequencies():
    """A 20-element simply supported beam: f1..f3 within 0.1 % of (n² π / (2 L²)) sqrt(EI/m)."""
    from rpvuq.fe.modal import modal_analysis
    from rpvuq.models.beams import beam_model

    length, rigidity, mass = 10.0, 2.0e7, 100.0
    model = beam_model(length, rigidity, mass, "simply_supported", 20)
    system = model.system
    basis = modal_analysis(system.stiffness, system.mass, n_modes=3, transform=system.transform)
    ds = modes_dataset(basis, node_coordinates=model.structure.nodes)
    exact = np.arange(1, 4) ** 2 * np.pi / (2 * length**2) * np.sqrt(rigidity / mass)
    np.testing.assert_allclose(ds["frequency_hz"], exact, rtol=1e-3)
    # mode 1 is the half sine: its uz values follow sin(pi x / L) up to a factor
    uz = ds["mode_shape"].sel(mode=1).where(ds["component"] == "uz", drop=True)
    x = uz["x"].values
    shape = uz.values / uz.values[np.argmax(np.abs(uz.values))]
    np.testing.assert_allclose(shape, np.sin(np.pi * x / length), atol=1e-3)


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        ({"shapes": np.zeros((17, 4))}, "multiple of 6"),
        ({"omega": np.zeros(3)}, "inconsistent shapes"),
        ({"effective_mass": np.zeros((4, 3))}, "inconsistent shapes"),
    ],
)
def test_modes_dataset_rejects_inconsistent_bases(change, expected):
    basis = toy_basis()
    for key, value in change.items():
        setattr(basis, key, value)
    with pytest.raises(ConfigError, match=expected):
        modes_dataset(basis)


def test_modes_dataset_rejects_bad_node_coordinates_and_non_bases():
    with pytest.raises(ConfigError, match=r"node_coordinates.*\(3, 3\)"):
        modes_dataset(toy_basis(), node_coordinates=np.zeros((2, 3)))
    with pytest.raises(ConfigError, match="ModalBasis"):
        modes_dataset(object())
