"""Case kinds, their registry, and reading a case file into a validated, frozen case object."""

import copy
import dataclasses
import re
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rpvuq.config.rules import (
    NAME_PATTERN,
    REQUIRED,
    Bool,
    Choice,
    Text,
    bad_type,
    read_table,
    required_table,
)
from rpvuq.errors import ConfigError
from rpvuq.files import check_file_name, contained, read_text
from rpvuq.paths import data_directory

__all__ = [
    "CASE_KINDS",
    "MAX_CASE_BYTES",
    "Case",
    "CaseInfo",
    "case_file",
    "case_to_dict",
    "input_files",
    "load_case",
    "parse_case",
    "read_base_case",
    "read_top_level",
    "register_case_kind",
    "set_value",
    "with_values",
]


#: Largest case file accepted [bytes] (a real one is a few kB).
MAX_CASE_BYTES = 2**20

#: Case classes by ``case.kind``. Each class has a ``KIND`` string, a classmethod
#: ``from_dict(data, *, base_dir, source_path, allow_external_files)`` that validates a parsed
#: TOML mapping, a method ``to_dict()`` giving back such a mapping, and a method ``summary()``
#: giving one line of text.
CASE_KINDS: dict[str, type] = {}


def register_case_kind(cls: type) -> type:
    """Register a case class under ``cls.KIND`` (usable as a class decorator); returns ``cls``.

    Raises ConfigError if ``cls`` lacks the case interface or its kind is already registered.
    """
    kind = getattr(cls, "KIND", None)
    if not isinstance(kind, str) or not kind:
        raise ConfigError(f"cls = {cls!r}: expected a class with a non-empty KIND string")
    for method in ("from_dict", "to_dict", "summary"):
        if not callable(getattr(cls, method, None)):
            raise ConfigError(f"cls = {cls!r}: expected a class with a {method}() method")
    if kind in CASE_KINDS and CASE_KINDS[kind] is not cls:
        raise ConfigError(f"cls.KIND = {kind!r}: this case kind is already registered")
    CASE_KINDS[kind] = cls
    return cls


@dataclass(frozen=True)
class CaseInfo:
    """The ``[case]`` table.

    Attributes
    ----------
    kind : str
        The case kind, a key of :data:`CASE_KINDS`.
    name : str
        1 to 128 letters, digits, ``_``, ``-`` and ``.`` (it names the output file).
    allow_external_files : bool
        Whether the data and model files the case names may lie outside the case file's folder
        tree and the bundled data (default false: a case from elsewhere cannot make rpvuq read
        arbitrary files).
    description : str
        Free text for the reader of the results and the report (at most 4,000 characters;
        stored in the Dataset's ``case_description``, escaped in the report). Default "".
    """

    kind: str
    name: str
    allow_external_files: bool = False
    description: str = ""

    def to_dict(self) -> dict[str, Any]:
        """The ``[case]`` table (``allow_external_files`` only when true, ``description`` only
        when given)."""
        out: dict[str, Any] = {"kind": self.kind, "name": self.name}
        if self.allow_external_files:
            out["allow_external_files"] = True
        if self.description:
            out["description"] = self.description
        return out


_CASE_NAME = Text(
    NAME_PATTERN,
    "a non-empty name of at most 128 letters, digits, '_', '-' and '.' (it names the output file)",
)


_DESCRIPTION = Text(re.compile(r".{0,4000}", re.DOTALL), "free text of at most 4,000 characters")


def _read_case_info(data: Mapping, allow_external_files: bool = False) -> CaseInfo:
    table = required_table(data, "case")
    kinds = tuple(sorted(CASE_KINDS))
    rules = {
        "kind": (Choice(kinds), REQUIRED),
        "name": (_CASE_NAME, REQUIRED),
        "allow_external_files": (Bool(), False),
        "description": (_DESCRIPTION, ""),
    }
    values = read_table(table, "case", rules)
    values["allow_external_files"] = values["allow_external_files"] or allow_external_files
    return CaseInfo(**values)


def case_file(value: str, base_dir: Path, key: str, info: CaseInfo, *, hint: str = "") -> Path:
    """A data file a case names (``key = value``): resolved against ``base_dir``, an existing
    regular file, and inside the case file's folder tree or the bundled data unless
    ``case.allow_external_files`` (or the reader's ``allow_external_files``) says otherwise."""
    path = check_file_name(value, key)
    path = path if path.is_absolute() else base_dir / path
    if not info.allow_external_files:
        path = contained(path, (base_dir, data_directory()), key)
    try:
        resolved = path.resolve()
    except (OSError, RuntimeError) as exc:
        raise ConfigError(f"{key} = {value!r}: cannot resolve the path: {exc}") from None
    if not resolved.is_file():
        raise ConfigError(f"{key} = {value!r}: file not found ({resolved}){hint}")
    return resolved


def read_top_level(cls: type, data: Mapping, allow_external_files: bool = False) -> "CaseInfo":
    """The ``[case]`` table of a case of kind ``cls.KIND``, after refusing unknown top-level
    tables (``cls._TABLES`` are accepted); ``allow_external_files`` is or-ed into its key."""
    unknown = sorted(set(data) - set(cls._TABLES))
    if unknown:
        raise ConfigError(
            f"{', '.join(map(str, unknown))}: unknown top-level "
            f"key{'s' if len(unknown) > 1 else ''}; accepted: {', '.join(sorted(cls._TABLES))}"
        )
    info = _read_case_info(data, allow_external_files)
    if info.kind != cls.KIND:
        raise ConfigError(f"case.kind = {info.kind!r}: expected {cls.KIND!r} for {cls.__name__}")
    return info


def parse_case(
    data: Mapping,
    base_dir: str | Path = ".",
    *,
    source_path: str | Path | None = None,
    allow_external_files: bool = False,
):
    """Validate a parsed case mapping and return the frozen case object of its ``case.kind``.

    Parameters
    ----------
    data : Mapping
        The case as parsed from TOML (nested dicts, lists, str, int, float, bool).
    base_dir : str or Path
        Directory against which relative file names in the case (``profile.file``) resolve.
    source_path : str or Path, optional
        The case file the mapping came from, stored on the case.
    allow_external_files : bool
        Accept data and model files outside ``base_dir``'s tree and the bundled data (as the
        case key ``case.allow_external_files = true`` does); default False.

    Returns
    -------
    case
        An instance of ``CASE_KINDS[data["case"]["kind"]]``, e.g. :class:`BeamMovingLoadCase`.

    Raises
    ------
    ConfigError
        On any invalid, unknown or missing key; the message names its key path.
    """
    if not isinstance(data, Mapping):
        raise bad_type("data", data, "a mapping (a parsed TOML document)")
    info = _read_case_info(data)
    base = Path(base_dir)
    source = None if source_path is None else Path(source_path)
    return CASE_KINDS[info.kind].from_dict(
        data, base_dir=base, source_path=source, allow_external_files=allow_external_files
    )


def load_case(path: str | Path, *, allow_external_files: bool = False):
    """Read a TOML case file and return its validated, frozen case object.

    Parameters
    ----------
    path : str or Path
        The case file. Relative file names inside it resolve against its directory.
    allow_external_files : bool
        Accept data and model files outside the case file's folder tree and the bundled data
        (see :func:`parse_case`).

    Raises
    ------
    ConfigError
        If the file is missing, unreadable, not a regular file, larger than
        :data:`MAX_CASE_BYTES`, not UTF-8, not valid TOML, or holds an invalid case; the message
        starts with the file name.
    """
    if not isinstance(path, str | Path):
        raise bad_type("path", path, "a file path (str or pathlib.Path)")
    text = read_text(path, what="case file", max_bytes=MAX_CASE_BYTES)
    path = Path(path)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: TOML syntax error: {exc}") from None
    except RecursionError:
        raise ConfigError(f"{path}: TOML syntax error: arrays or tables nested too deep") from None
    try:
        resolved = path.resolve()
        return parse_case(
            data,
            resolved.parent,
            source_path=resolved,
            allow_external_files=allow_external_files,
        )
    except ConfigError as exc:
        raise ConfigError(f"{path}: {exc}") from None


_BASE_FILE = Text(re.compile(r".+"), "a case file relative to this file")


def read_base_case(
    data: Mapping, base_dir: Path, info: CaseInfo, kind: str | tuple[str, ...] = "launch"
):
    """``(case, path)`` of the ``[base] case = "FILE"`` a study case stands on: read and
    validated as a case file (relative to ``base_dir``, under the same file rules), of ``kind``
    (or of one of the kinds of a tuple).
    """
    table = read_table(required_table(data, "base"), "base", {"case": (_BASE_FILE, REQUIRED)})
    path = case_file(table["case"], base_dir, "base.case", info)
    try:
        base = load_case(path, allow_external_files=info.allow_external_files)
    except ConfigError as exc:
        raise ConfigError(f"base.case: {exc}") from None
    kinds = (kind,) if isinstance(kind, str) else tuple(kind)
    if base.kind not in kinds:
        raise ConfigError(
            f"base.case = {table['case']!r}: a {base.kind!r} case; expected "
            + " or ".join(map(repr, kinds))
        )
    return base, path


def case_to_dict(case) -> dict[str, Any]:
    """Return the TOML-style mapping of a case; ``parse_case`` of it gives an equal case.

    Every key is written out, defaults included, except those the configuration rejects (e.g.
    ``solver.modes`` with the newmark method). File names are written as absolute paths.
    """
    if type(case) not in CASE_KINDS.values():
        raise bad_type("case", case, "a case object of a registered kind")
    return case.to_dict()


def input_files(case) -> tuple[Path, ...]:
    """The files a case reads: its case file and every data or model file it names."""
    found: list[Path] = []

    def walk(value):
        if isinstance(value, Path):
            found.append(value)
        elif dataclasses.is_dataclass(value) and not isinstance(value, type):
            for item in dataclasses.fields(value):
                if item.name != "base_dir":
                    walk(getattr(value, item.name))
        elif isinstance(value, str) and value.endswith(".toml") and Path(value).is_absolute():
            found.append(Path(value))  # a model file named by a launch case (stored absolute)
        elif isinstance(value, tuple):
            for item in value:
                walk(item)

    walk(case)
    return tuple(dict.fromkeys(found))


_INDEX = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)(?:\[(\d+)\])?")


def set_value(data: dict, key: str, value: Any) -> None:
    """Set the dotted ``key`` (``motion.exit_velocity``, ``vehicles[1].force``) in a case
    mapping in place; tables on the way are created, array entries must exist."""
    if not isinstance(key, str) or not key:
        raise bad_type("key", key, "a dotted case key such as 'motion.exit_velocity'")
    parts = key.split(".")
    node: Any = data
    for number, part in enumerate(parts):
        match = _INDEX.fullmatch(part)
        if match is None:
            raise ConfigError(f"{key}: not a case key (expected names like motion.exit_velocity)")
        name, index = match.group(1), match.group(2)
        last = number == len(parts) - 1
        if index is None:
            if last:
                node[name] = value
                return
            node = node.setdefault(name, {})
            if not isinstance(node, dict):
                raise ConfigError(f"{key}: {name} is a value, not a table")
            continue
        entries = node.get(name)
        if not isinstance(entries, list) or int(index) >= len(entries):
            size = len(entries) if isinstance(entries, list) else 0
            raise ConfigError(f"{key}: {name} has {size} entries; index {index} is not one of them")
        if last:
            entries[int(index)] = value
            return
        node = entries[int(index)]


def with_values(case, values: Mapping[str, Any]):
    """A new, validated case: ``case`` with the dotted keys of ``values`` changed.

    The case is written out (:func:`case_to_dict`), the values set, and the mapping read again
    as a case file would be (same folder for relative files, same file rules), so a variant is
    checked exactly as the original was and an error names the key it came from.

    >>> from rpvuq.config import load_case
    >>> case = load_case("experiments/beam/simply_supported_moving_force.toml")
    >>> case.with_values({"motion.speed": 50.0}).motion.speed
    50.0
    """
    if not isinstance(values, Mapping):
        raise bad_type("values", values, "a mapping {dotted key: value}")
    data = copy.deepcopy(case_to_dict(case))
    for key, value in values.items():
        set_value(data, key, value)
    return parse_case(
        data,
        case.base_dir,
        source_path=case.source_path,
        allow_external_files=case.case.allow_external_files,
    )


class Case:
    """What every case kind shares: its ``kind`` and ``name`` and :meth:`with_values`."""

    @property
    def kind(self) -> str:
        """The case kind (``case.kind``)."""
        return self.case.kind

    @property
    def name(self) -> str:
        """The case name (``case.name``)."""
        return self.case.name

    def with_values(self, values: Mapping[str, Any]):
        """A validated variant of this case (see :func:`with_values`)."""
        return with_values(self, values)
