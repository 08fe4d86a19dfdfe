"""The documents' examples run as written and show what the code gives.

Documents: ``README.md``, every ``experiments/*/README.md`` and ``tests/README.md``.

Python examples. Every ```python block starts with ``# doc: NAME`` (names unique over all the
documents), optionally followed by ``rtol=R``; the next fenced block of the same document is a
```text block holding what the example prints. The test runs the block in a fresh namespace
from the repository root (the examples use paths relative to it), captures its stdout and
compares it with the text block token by token. A token is a number (``7``, ``3.580``,
``-5.2e-07``) or a run of other non-blank characters. Words must be equal. A number d shown in
the document, its last digit in the place u (1 for ``7``, 0.001 for ``3.580``, 1e-8 for
``-5.2e-07``), agrees with the number p the code prints when

    |p - d| <= u/2 + R |d|.

The examples print with the document's digits, so with R = 0 this says the printed digits are
the document's: a change of one unit in the last digit fails. R is 0 unless the block states
it; a block whose figures come from an iterative solve states the solver's relative tolerance
(another machine's round-off may stop the iteration at another iterate within it). Examples
print no round-off-sized number (they print a comparison with a bound instead), so the rule
holds on any BLAS.

Command lines. A ```console block holds ``$ rpvuq ARGS`` lines, each followed by its output; the
test runs ``rpvuq.cli.main(ARGS)`` in a temporary folder (arguments naming a file of the
repository made absolute, so outputs land in the temporary folder), expects exit status 0 and
compares its stdout with the shown output by the same rule (R = 0).

Case files: every ```toml block is a case and must pass the case reader. Every fenced block has
one of the languages above, ```bash (only the README's first block, the set-up commands) or
none (synopses and listings, not run). Tables and figures the documents quote from committed
experiment outputs are compared with those files (the ``test_quoted_*`` tests), by the same
half-unit rule.
"""

import ast
import contextlib
import io
import os
import re
import shlex
import tomllib
from pathlib import Path

import pytest

from rpvuq.cli import main as rpvuq_main
from rpvuq.config import parse_case

ROOT = Path(__file__).resolve().parents[1]
DOCUMENTS = [
    ROOT / "README.md",
    *sorted((ROOT / "experiments").glob("*/README.md")),
    ROOT / "tests" / "README.md",
]
FENCE = re.compile(r"^```([\w-]*)\n(.*?)^```$", flags=re.S | re.M)
LANGUAGES = {"python", "text", "toml", "console", "bash", ""}
NUMBER = r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?"
TOKEN = re.compile(rf"{NUMBER}|[^\s\d+\-.]+|[+\-.]")
HEADER = re.compile(r"# doc: (\S+)(?: rtol=(\S+))?\n")


def _relative(path: Path) -> str:
    return str(path.relative_to(ROOT))


def _blocks(path: Path) -> list[tuple[str, str]]:
    """The fenced blocks of a document, in order: (language, body)."""
    return [(m.group(1), m.group(2)) for m in FENCE.finditer(path.read_text())]


BLOCKS = {_relative(p): _blocks(p) for p in DOCUMENTS}
TEXT = (ROOT / "README.md").read_text()


def _examples() -> list[tuple[str, str, float, str, str]]:
    """(document, name, rtol, code, expected output) of every python block."""
    found = []
    for doc, blocks in BLOCKS.items():
        for k, (language, body) in enumerate(blocks):
            if language != "python":
                continue
            header = HEADER.match(body)
            name = header.group(1) if header else f"<unnamed block {k} of {doc}>"
            rtol = float(header.group(2)) if header and header.group(2) else 0.0
            after = blocks[k + 1] if k + 1 < len(blocks) else ("", "")
            expected = after[1] if after[0] == "text" else None
            found.append((doc, name, rtol, body, expected))
    return found


EXAMPLES = _examples()


def _tokens(text: str) -> list[str]:
    return TOKEN.findall(text)


def _is_number(token: str) -> bool:
    return re.fullmatch(NUMBER, token) is not None


def _unit(token: str) -> float:
    """The place value of the last digit of a number as written."""
    mantissa, _, exponent = token.lower().partition("e")
    decimals = len(mantissa.partition(".")[2])
    return 10.0 ** (int(exponent or 0) - decimals)


def agree(shown: str, printed: str, rtol: float = 0.0) -> bool:
    """Whether the number ``printed`` is the number ``shown`` within its printed precision."""
    d, p = float(shown), float(printed)
    return abs(p - d) <= 0.5 * _unit(shown) * (1 + 1e-9) + rtol * abs(d)


def assert_same_output(printed: str, shown: str, rtol: float, where: str) -> None:
    """Words equal, numbers within half a unit of the shown last digit (plus ``rtol``)."""
    got, want = _tokens(printed), _tokens(shown)
    context = f"{where}: printed\n{printed}\ndocument shows\n{shown}"
    assert len(got) == len(want), f"{context}\n({len(got)} tokens against {len(want)})"
    for g, w in zip(got, want, strict=True):
        if _is_number(w) and _is_number(g):
            assert agree(w, g, rtol), f"{context}\n(printed {g}, document shows {w})"
        else:
            assert g == w, f"{context}\n(printed {g!r}, document shows {w!r})"


def run_example(code: str, name: str) -> tuple[dict, str]:
    """Execute an example from the repository root; return its namespace and stdout."""
    here = os.getcwd()
    out = io.StringIO()
    namespace: dict = {"__name__": f"doc_example_{name}"}
    os.chdir(ROOT)
    try:
        with contextlib.redirect_stdout(out):
            exec(compile(code, f"example {name!r}", "exec"), namespace)
    finally:
        os.chdir(here)
    return namespace, out.getvalue()


# --- the set-up commands and the documents' structure --------------------------------------------
def test_the_readme_starts_with_the_two_setup_commands():
    first = re.search(r"```bash\n(.*?)```", TEXT, flags=re.S).group(1).strip().splitlines()
    assert TEXT.index("```bash") < TEXT.index("\n## ")
    assert len(first) == 2
    assert first[0].startswith("python3 -m pip install . && rpvuq run ")
    assert first[1] == 'python3 -m pip install ".[test]" && python3 -m pytest -n 2'
    assert (ROOT / first[0].split("rpvuq run ")[1].split()[0]).is_file()
    ci = (ROOT / ".ci" / "run").read_text()
    assert first[1] in ci


def test_the_topic_documents_exist_and_the_readme_points_at_them():
    for topic in ("models", "rails", "launch", "spectral", "transients", "benchmarks", "beam"):
        path = f"experiments/{topic}/README.md"
        assert (ROOT / path).is_file() and path in BLOCKS
        assert f"`{path}`" in TEXT
    assert "`tests/README.md`" in TEXT


def test_every_block_has_a_known_language_and_every_example_its_output():
    for doc, blocks in BLOCKS.items():
        for k, (language, _) in enumerate(blocks):
            assert language in LANGUAGES, f"{doc}: block {k} is ```{language}"
            if language == "bash":
                assert doc == "README.md" and k == 0, f"{doc}: a bash block is not run"
    names = [name for _, name, _, _, _ in EXAMPLES]
    assert not [n for n in names if n.startswith("<")], "a python block lacks '# doc: NAME'"
    assert len(set(names)) == len(names), "example names must be unique"
    missing = [f"{doc}: {name}" for doc, name, _, _, expected in EXAMPLES if not expected]
    assert not missing, f"python blocks without a ```text block of their output: {missing}"
    texts = sum(1 for blocks in BLOCKS.values() for language, _ in blocks if language == "text")
    assert texts == len(EXAMPLES), "a ```text block that follows no python block"


# --- the python examples ------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("doc", "name", "rtol", "code", "expected"),
    EXAMPLES,
    ids=[f"{doc}:{name}" for doc, name, *_ in EXAMPLES],
)
def test_example_prints_what_the_document_shows(doc, name, rtol, code, expected):
    _, printed = run_example(code, name)
    assert_same_output(printed, expected, rtol, f"{doc} example {name!r}")


def test_the_comparison_rule():
    """The rule itself: half a unit of the shown last digit, words exact."""
    assert agree("5.06", "5.06") and not agree("5.06", "5.07") and not agree("5.06", "5.05")
    assert agree("5.06", "5.0649") and not agree("5.06", "5.0651")
    assert agree("-5.2e-07", "-5.2e-07") and not agree("-5.2e-07", "-5.3e-07")
    assert agree("7", "7") and not agree("7", "8")
    assert agree("1.000", "1.0004", rtol=0) and agree("100.0", "100.05", rtol=1e-3)
    assert _tokens("frp_bulkhead_1 3.14, x=-2.05e-05 Hz") == [
        "frp_bulkhead_",
        "1",
        "3.14",
        ",",
        "x=",
        "-2.05e-05",
        "Hz",
    ]
    with pytest.raises(AssertionError):
        assert_same_output("peak 1.13 m/s", "peak 1.13 m/s²", 0.0, "rule")
    with pytest.raises(AssertionError):
        assert_same_output("3 iterations", "3 iterations 2", 0.0, "rule")


# --- the command lines --------------------------------------------------------------------------
def _transcripts() -> dict[str, list[tuple[str, str]]]:
    """Every ``$ rpvuq`` command line shown: {command: [(document, expected output), ...]}."""
    found: dict[str, list[tuple[str, str]]] = {}
    for doc, blocks in BLOCKS.items():
        for language, body in blocks:
            if language != "console":
                continue
            parts = re.split(r"^\$ (.*)\n", body, flags=re.M)
            assert parts[0] == "", f"{doc}: a console block starts with '$ rpvuq ...'"
            for command, output in zip(parts[1::2], parts[2::2], strict=True):
                found.setdefault(command, []).append((doc, output))
    return found


TRANSCRIPTS = _transcripts()


@pytest.mark.parametrize("command", list(TRANSCRIPTS))
def test_command_line_prints_what_the_documents_show(command, tmp_path):
    """Each command runs once; every document that shows it is compared with its output."""
    words = shlex.split(command)
    assert words[0] == "rpvuq", f"only rpvuq commands are run, not {command!r}"
    args = [str(ROOT / w) if (ROOT / w).is_file() else w for w in words[1:]]
    here = os.getcwd()
    out = io.StringIO()
    os.chdir(tmp_path)
    try:
        with contextlib.redirect_stdout(out):
            status = rpvuq_main(args)
    finally:
        os.chdir(here)
    assert status == 0, f"{command} exited with {status}"
    for doc, expected in TRANSCRIPTS[command]:
        assert_same_output(out.getvalue(), expected, 0.0, f"{doc}: $ {command}")


# --- the case files -----------------------------------------------------------------------------
CASES = [(doc, body) for doc, blocks in BLOCKS.items() for lang, body in blocks if lang == "toml"]


@pytest.mark.parametrize(("doc", "body"), CASES, ids=[f"{d}:{k}" for k, (d, _) in enumerate(CASES)])
def test_case_file_blocks_are_valid_cases(doc, body):
    data = tomllib.loads(body)
    # a trimmed block is read from the folder its relative files live in
    folder = {"launch": "launch", "beam_moving_load": "beam", "sweep": ""}[data["case"]["kind"]]
    case = parse_case(data, base_dir=ROOT / "experiments" / folder)
    assert case.kind == data["case"]["kind"]


# --- figures quoted from committed experiment outputs -------------------------------------------
def _table(doc: str, first_header: str) -> list[list[str]]:
    """The body rows of the markdown table in ``doc`` whose first header cell is given."""
    lines = (ROOT / doc).read_text().splitlines()
    start = next(
        k
        for k, line in enumerate(lines)
        if line.startswith("|") and line.split("|")[1].strip() == first_header
    )
    rows = []
    for line in lines[start + 2 :]:
        if not line.startswith("|"):
            break
        rows.append([c.strip() for c in line.strip().strip("|").split("|")])
    assert rows, f"{doc}: no rows under the table headed {first_header!r}"
    return rows


def _numbers(text: str) -> list[str]:
    return re.findall(NUMBER, text)


def _assert_numbers_agree(shown: str, source: list[float] | list[str], where: str) -> None:
    """The numbers written in ``shown`` are ``source`` within half a unit of their last digit."""
    written = _numbers(shown)
    assert len(written) == len(source), f"{where}: {shown!r} against {source!r}"
    for w, s in zip(written, source, strict=True):
        assert agree(w, str(s)), f"{where}: the document shows {w}, the output file {s}"


def _summary_rows() -> dict:
    text = (ROOT / "experiments" / "spectral" / "figures" / "summary.md").read_text()
    rows = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) == 8 and cells[0] in ("engine", "rocket_exhaust"):
            rows[cells[0], cells[1]] = cells
    return rows


def test_quoted_random_vibration_table_is_the_summary():
    """The spectral README's table against experiments/spectral/figures/summary.md: RMS and the
    Der Kiureghian peak of each source (exhaust from rest, stationary in brackets)."""
    doc = "experiments/spectral/README.md"
    summary = _summary_rows()
    rows = _table(doc, "sensor")
    assert [r[0] for r in rows] == [k[1] for k in summary if k[0] == "engine"]
    for sensor, e_rms, e_peak, x_rms, x_peak in rows:
        eng, exh = summary["engine", sensor], summary["rocket_exhaust", sensor]
        source = [_numbers(eng[2])[0], eng[7], _numbers(exh[2])[0], *_numbers(exh[7])]
        _assert_numbers_agree(f"{e_rms} {e_peak} {x_rms} {x_peak}", source, f"{doc} {sensor}")
    text = (ROOT / doc).read_text()
    quoted = re.search(r"W = (\S+) kW, OASPL on the surface\s+(\S+)–(\S+) dB", text)
    summary_text = (ROOT / "experiments" / "spectral" / "figures" / "summary.md").read_text()
    source = re.search(r"W = (\d+) W; OASPL on the surface (\S+)–(\S+) dB", summary_text)
    assert quoted and source
    _assert_numbers_agree(
        " ".join(quoted.groups()), [float(source[1]) / 1e3, *source.groups()[1:]], doc
    )
    modes = re.search(r"(\d+) modes to 2000 Hz", summary_text)[1]
    assert f"{modes} modes to 2000 Hz" in text


def _dict_after(lines: list[str], marker: str, skip: int = 0) -> dict:
    """The dict literal on the line ``skip`` lines after the first line starting with marker."""
    i = next(k for k, line in enumerate(lines) if line.strip().startswith(marker))
    line = lines[i + skip]
    return ast.literal_eval(line[line.index("{") : line.rindex("}") + 1])


TRANSIENTS = ROOT / "experiments" / "transients" / "results.txt"


def test_quoted_transient_peaks_are_the_results_file():
    """The transients README's peak table against experiments/transients/results.txt."""
    doc = "experiments/transients/README.md"
    lines = TRANSIENTS.read_text().splitlines()
    it_band = _dict_after(lines, "initial_transient (free, 200 Hz band)", 1)
    it_raw = _dict_after(lines, "initial_transient (free, 200 Hz band)", 2)
    rel_band = _dict_after(lines, "peak |z acc| [m/s²], 200 Hz band", 0)
    rel_raw = _dict_after(lines, "peak |z acc| [m/s²], 200 Hz band", 1)
    rows = _table(doc, "sensor")
    assert [r[0] for r in rows] == list(it_band)
    for sensor, initial, release in rows:
        source = [it_band[sensor], it_raw[sensor], rel_band[sensor], rel_raw[sensor]]
        _assert_numbers_agree(f"{initial} {release}", source, f"{doc} {sensor}")


# (document pattern, results-file pattern): the numbers each captures must agree
TRANSIENT_PROSE = [
    (
        r"40 m/s after 14 m needs s = (\S+),\s+breaks the pin at (\S+) ms and meets the brake at "
        r"(\S+) s \(36 m/s: s = (\S+), (\S+) ms,\s+(\S+) s\)",
        r"exit 40 m/s: thrust scale (\S+), pin break (\S+) ms, brake contact (\S+) s.*\n"
        r"exit 36 m/s: thrust scale (\S+), pin break (\S+) ms, brake contact (\S+) s",
    ),
    (r"jumps from 0 to (\S+) m/s² at the break", r"a at break (\S+) m/s²"),
    (
        r"t\* = contact \+ (\S+) ms \(held frame: (\S+) ms\), mass fraction\s+(\S+), projection "
        r"residuals (\S+) \(displacement\) and (\S+) \(velocity",
        r"t\* = contact \+ (\S+) ms, mass fraction (\S+), residual u (\S+), u̇ (\S+)\n"
        r"(?:.*\n)*?release \(held braking, approximation\): t\* = contact \+ (\S+) ms",
    ),
    (
        r"the RPV's (\S+) J \((\S+) kinetic, (\S+) strain\)\s+become (\S+) J in the free modes "
        r"\(truncation (\S+) J\), (\S+) J stay with the shuttle",
        r"'kinetic_before': (\S+), 'strain_before': (\S+), 'rpv_before': (\S+),.*"
        r"'free_modes': (\S+),.*'truncation': (\S+),.*'left_with_shuttle': (\S+)\}",
    ),
    (r"the brake lets go (\S+) ms after\s+contact", r"brake lets go (\S+) ms after contact"),
    (r"pin force \((\S+) kN on\s+the bundled case\)", r"pin force before the break (\d+) N"),
    (r"holding force `λ` \(`restraint_force`; up to (\S+) kN", r"max \|λ\| (\d+) N"),
]


def _reorder(source: tuple, doc_pattern: str) -> list[float]:
    """The results file's captures in the order the document quotes them."""
    values = [float(s.rstrip(",")) for s in source]
    if doc_pattern.startswith(r"t\* = contact"):  # file: t*, fraction, u, u̇, held t*
        return [values[0], values[4], values[1], values[2], values[3]]
    if doc_pattern.startswith("the RPV's"):  # file: kinetic, strain, total, free, trunc., left
        return [values[2], values[0], values[1], values[3], values[4], values[5]]
    if "kN" in doc_pattern:
        return [values[0] / 1e3]
    return values


@pytest.mark.parametrize(("doc_pattern", "file_pattern"), TRANSIENT_PROSE)
def test_quoted_transient_figures_are_the_results_file(doc_pattern, file_pattern):
    doc = "experiments/transients/README.md"
    quoted = re.search(doc_pattern, (ROOT / doc).read_text())
    source = re.search(file_pattern, TRANSIENTS.read_text())
    assert quoted, f"{doc} no longer says {doc_pattern!r}"
    assert source, f"results.txt no longer says {file_pattern!r}"
    _assert_numbers_agree(" ".join(quoted.groups()), _reorder(source.groups(), doc_pattern), doc)


def test_quoted_release_cutoff_peaks_are_the_results_file():
    """The raw engine-mount release peaks quoted against the free-RPV cut-off (ramp 0 and 1 ms)
    and the band-limited metal-bulkhead peaks with and without the ramp at 1000 Hz."""
    doc = "experiments/transients/README.md"
    text = (ROOT / doc).read_text()
    lines = TRANSIENTS.read_text().splitlines()
    raw = {}
    band = {}
    for line in lines:
        m = re.match(
            r"\s+(\d+) Hz \(\s*\d+ modes\), ramp (\d) ms: band (\{.*?\}) raw (\{.*\})", line
        )
        if m:
            raw[int(m[1]), int(m[2])] = ast.literal_eval(m[4])["engine_mount"]
            band[int(m[1]), int(m[2])] = ast.literal_eval(m[3])
    cutoffs = (500, 700, 1000, 2000)
    quoted = re.search(
        r"mount (\S+) / (\S+) / (\S+) / (\S+) m/s² at 500 / 700 / 1000 / 2000 Hz", text
    )
    _assert_numbers_agree(" ".join(quoted.groups()), [raw[c, 0] for c in cutoffs], doc)
    quoted = re.search(r"\(1 ms: raw (\S+) / (\S+) / (\S+) / (\S+) m/s²", text)
    _assert_numbers_agree(" ".join(quoted.groups()), [raw[c, 1] for c in cutoffs], doc)
    quoted = re.search(r"metal bulkhead (\S+) against (\S+) m/s²", text)
    source = [band[1000, 1]["metal_bulkhead_1"], band[1000, 0]["metal_bulkhead_1"]]
    _assert_numbers_agree(" ".join(quoted.groups()), source, doc)


def test_quoted_scenario_envelope_is_the_scenario_study():
    """The launch README's envelope table against experiments/launch/scenario_study.txt."""
    doc = "experiments/launch/README.md"
    lines = (ROOT / "experiments" / "launch" / "scenario_study.txt").read_text().splitlines()
    envelope = {}
    case = None
    for line in lines:
        m = re.match(r"(\w+): exit velocity (\d+) m/s", line)
        if m:
            case = m[2]
        elif line.startswith("envelope"):
            words = line.split()
            envelope[case, words[1]] = words[2:]
    rows = _table(doc, "launch")
    assert len(rows) == len(envelope) == 4
    for launch, source, *peaks in rows:
        key = (launch.split()[0], source)
        _assert_numbers_agree(" ".join(peaks), envelope[key], f"{doc} {launch} {source}")


def test_quoted_model_frequencies_are_the_calibration_report():
    """The models README's table against experiments/models/calibration.txt: each model's first
    five elastic frequencies and its targets, and the masses."""
    doc = "experiments/models/README.md"
    report = (ROOT / "experiments" / "models" / "calibration.txt").read_text()
    found: dict[str, list] = {}
    for m in re.finditer(
        r"^(launcher|free_rpv|rpv_shuttle)\s+\d+\s+\d+\s+(\S+)\s+(\S+)", report, re.M
    ):
        found.setdefault(m[1], []).append((m[2], m[3]))
    masses = dict(re.findall(r"^(\w+): total mass (\S+) kg", report, flags=re.M))
    rows = _table(doc, "model")
    assert sorted(r[0].strip("`") for r in rows) == sorted(found) == sorted(masses)
    for row in rows:
        model = row[0].strip("`")
        frequencies, targets = zip(*found[model], strict=True)
        # "f1, ..., f5 [on rigid rails | free–free, after six rigid-body modes] (targets)"
        _assert_numbers_agree(row[5], [*frequencies, *targets], f"{doc} {model}")
        _assert_numbers_agree(row[4].split()[0], [masses[model]], f"{doc} {model} mass")


def _participation(model: str) -> list[tuple[str, str]]:
    """(frequency, sensor participation) rows of one model in sensor_participation.txt."""
    text = (ROOT / "experiments" / "models" / "sensor_participation.txt").read_text()
    block = text[text.index(f"{model} (") :].split("\n\n")[0]
    return re.findall(r"^\s+\d+\s+(\S+)\s+(\S+)\s", block, flags=re.M)


def test_quoted_sensor_participation_is_the_study_output():
    """The models README's 'What the sensors see' against sensor_participation.txt: the modes it
    calls invisible have 0.000 at the sensors, and each quoted (frequency, participation) pair
    is a row of the file."""
    doc = "experiments/models/README.md"
    text = " ".join((ROOT / doc).read_text().split())
    rows = _participation("rpv_shuttle")
    invisible = re.search(r"On rigid rails the (.*?) Hz modes are invisible to them", text)[1]
    for f in _numbers(invisible):
        assert any(agree(f, g) and s == "0.000" for g, s in rows), f"{doc}: {f} Hz invisible?"
    quoted = re.search(
        r"the (\S+) Hz tailplane mode nearly so \((\S+)\); the sensor responses come from the "
        r"(\S+) Hz pitch-on-the-arms mode \((\S+)\), the wing and engine modes at (\S+) and (\S+) "
        r"Hz \((\S+), (\S+)\) and the (\S+) Hz heave \((\S+)\)",
        text,
    ).groups()
    pairs = [(quoted[0], quoted[1]), (quoted[2], quoted[3]), (quoted[4], quoted[6])]
    pairs += [(quoted[5], quoted[7]), (quoted[8], quoted[9])]
    for f, share in pairs:
        assert any(agree(f, g) and agree(share, s) for g, s in rows), f"{doc}: {f} Hz ({share})"
    free = _participation("free_rpv")
    tail_wing, bounce = re.search(
        r"four are tail or wing modes with ≤ (\S+) at the sensors; the \S+ Hz engine bounce has "
        r"(\S+)",
        text,
    ).groups()
    assert agree(tail_wing, max(s for _, s in free[:4])) and agree(bounce, free[4][1]), doc


def test_quoted_iteration_counts_are_the_iteration_study():
    """The launch README's whole-history iteration counts on the calibrated models (IQN-ILS and
    Aitken over the contact stiffnesses) against iteration_limits.txt."""
    doc = "experiments/launch/README.md"
    text = " ".join((ROOT / doc).read_text().split())
    quoted = re.search(r"\((\d+)–(\d+) iterations with IQN-ILS, (\d+)–(\d+) with Aitken", text)
    lines = (ROOT / "experiments" / "launch" / "iteration_limits.txt").read_text().splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith("reference models"))
    table = [line.split() for line in lines[start + 1 :] if re.match(r"\d", line)]
    table = table[: next(k for k, r in enumerate(table) if not r[0].startswith(("1e", "3e", "5e")))]
    aitken = [int(r[1]) for r in table]
    iqn = [int(r[5]) for r in table]
    source = [min(iqn), max(iqn), min(aitken), max(aitken)]
    assert [int(q) for q in quoted.groups()] == source, f"{doc}: {quoted[0]} against {source}"
