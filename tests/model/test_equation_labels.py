"""The equation labels of the code against docs/model.md.

Section 16 of docs/model.md maps each of the paper's equations to the C files and
functions that implement it and to the function of python/pam/model/reference.py that
implements it independently. The checks:

- every file the table names defines every function named with it, and cites the
  equation in a comment ("eq. 4", "eqs. 21, 22", "eqs. 23-27", "(eq. 30)"), or, where
  the cell says "(as ...)", cites what it names there instead;
- conversely, every equation label in c_src and fmu (comments and string literals) and in
  reference.py (comments and docstrings) is one the table gives for that same file. A
  header counts with its .c file; a file the table does not name may cite only
  equations the table has;
- every state rate that carries a label in the code (`ydot[P1] = ...; /* eq. 24 */` in
  c_src/pam, the rows of the rate lists in reference.py) carries the one that the state
  tables of sections 5 and 6 give, and every such row of the C layouts has one;
- every reading cited ("reading 5", "section 12 item 6", "sec. 12.3") is an item of
  section 12.

The first two work per file, so a label that names an equation its file implements
elsewhere passes them; the state rates are checked line by line.
"""

import ast
import io
import re
import shutil
import tokenize
from dataclasses import dataclass, field
from pathlib import Path

import pytest
from support.checkout import REPO

DOC = "docs/model.md"
C_DIRS = ("c_src", "fmu")
PHYSICS = "c_src/pam"
REF = "python/pam/model/reference.py"
REF_KEY = "reference.py"
# the equations the table must map, at least
REQUIRED = {2, 4, 5, 12, 13, 18, *range(20, 33)}
# the C files whose ydot rows are one-cell states, and the sections of their models
STATE_FILES = {"pam_pipeline.c": ("5", "6"), "pam_model1.c": ("5",), "pam_model2.c": ("6",)}

_WS = r"[\s*#]*"  # blanks, and the '*' or '#' that start a continued comment line
_NUM = r"(?:\(\d+\)|\d+)"
_SEP = rf"{_WS}(?:,{_WS}(?:and[\s*#]+)?|and[\s*#]+|/|&|[-\u2013]){_WS}"
LABEL = re.compile(rf"\b(?:eqs?\.|equations?){_WS}({_NUM}(?:{_SEP}{_NUM})*)", re.I)
READING = re.compile(
    r"\breadings?[\s*#]+(\d+)|\b(?:sec\.|section)[\s*#]*12(?:[\s*#]+item[\s*#]+|\.)(\d+)", re.I)


def numbers(group: str) -> set[int]:
    """The equations of one label's list: '21, 22' or '23-27' or '28 and 29'."""
    out: set[int] = set()
    previous = None
    for dash, token in re.findall(r"[^\d\-\u2013]*([-\u2013]?)\D*?(\d+)", group):
        number = int(token)
        out.update(range(previous, number + 1) if dash and previous and previous < number
                   else [number])
        previous = number
    return out


def labels(text: str) -> set[int]:
    return {n for m in LABEL.finditer(text) for n in numbers(m.group(1))}


def readings(text: str) -> set[int]:
    return {int(m.group(1) or m.group(2)) for m in READING.finditer(text)}


def located(text: str, first_line: int, pattern: re.Pattern, parse) -> list[tuple[int, int]]:
    """(number, line) of every match of pattern in a text that starts at first_line."""
    return [(n, first_line + text[:m.start()].count("\n"))
            for m in pattern.finditer(text) for n in parse(m.group(0))]


# ---------------------------------------------------------------- reading the sources
# a comment or a string literal of C: the leftmost match wins, so '//' inside a string
# is the string's, and a quote inside a comment the comment's
C_PIECE = re.compile(r'//[^\n]*|/\*.*?(?:\*/|\Z)|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'', re.S)


def c_code_only(text: str) -> str:
    """The text with comments and strings blanked, lines kept."""
    return C_PIECE.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)


def py_pieces(text: str) -> list[tuple[int, str]]:
    """(first line, text) of every comment and string of a Python file."""
    kinds = {tokenize.COMMENT, tokenize.STRING, getattr(tokenize, "FSTRING_MIDDLE", -1)}
    return [(tok.start[0], tok.string)
            for tok in tokenize.generate_tokens(io.StringIO(text).readline) if tok.type in kinds]


def py_definitions(text: str) -> set[str]:
    """Module-level functions and classes, and methods as 'Class.method'."""
    names = set()
    for node in ast.parse(text).body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        if isinstance(node, ast.ClassDef):
            names |= {f"{node.name}.{item.name}" for item in node.body
                      if isinstance(item, ast.FunctionDef)}
    return names


@dataclass
class Module:
    """A .c file with its header, or reference.py: what it cites and where."""
    labels: dict[int, list[str]] = field(default_factory=dict)
    readings: dict[int, list[str]] = field(default_factory=dict)
    definitions: set[str] = field(default_factory=set)
    code: str = ""

    def add(self, name: str, first_line: int, text: str) -> None:
        for n, line in located(text, first_line, LABEL, labels):
            self.labels.setdefault(n, []).append(f"{name}:{line}")
        for n, line in located(text, first_line, READING, readings):
            self.readings.setdefault(n, []).append(f"{name}:{line}")


def read_sources(root: Path) -> dict[str, Module]:
    """Modules keyed by their .c file's name ('pam_pipeline.c') and 'reference.py'."""
    modules: dict[str, Module] = {}
    for path in sorted(p for d in C_DIRS for p in (root / d).rglob("*.[ch]")):
        text = path.read_text(encoding="utf-8", errors="replace")
        module = modules.setdefault(path.stem + ".c", Module())
        for m in C_PIECE.finditer(text):
            module.add(path.name, text.count("\n", 0, m.start()) + 1, m.group(0))
        if path.suffix == ".c":
            module.code = c_code_only(text)
    text = (root / REF).read_text(encoding="utf-8")
    module = modules[REF_KEY] = Module(definitions=py_definitions(text), code=text)
    for line, piece in py_pieces(text):
        module.add(Path(REF).name, line, piece)
    return modules


def defines(module: Module, key: str, name: str) -> bool:
    if key == REF_KEY:
        return name in module.definitions
    pattern = rf"^[A-Za-z_][\w \t*]*?\b{re.escape(name)}[ \t]*[(\[]"
    return re.search(pattern, module.code, re.M) is not None


# ---------------------------------------------------------------- reading the document
def doc_section(doc: str, number: str) -> str:
    match = re.search(rf"^## {number}\. .*?(?=^## |\Z)", doc, re.M | re.S)
    assert match, f"{DOC} has no section {number}"
    return match.group(0)


def table(text: str, first_header: str) -> list[list[str]]:
    """The body rows of the first Markdown table whose first header cell is given."""
    rows, inside = [], False
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if not line.startswith("|"):
            if inside:
                break
            continue
        if not inside:
            inside = cells[0] == first_header
            continue
        if not set(cells[0]) <= set("-: "):
            rows.append(cells)
    return rows


@dataclass
class Entry:
    key: str  # 'pam_pipeline.c' or 'reference.py'
    functions: list[str]
    cites: str | None  # the text of "(as ...)", or None: the file cites the equation


def entries(cell: str, reference: bool) -> list[Entry]:
    out = []
    for part in cell.split(";"):
        cites = re.search(r"\(as ([^)]*)\)", part)
        part = re.sub(r"\(as [^)]*\)", "", part).strip()
        if not part or part in ("\u2014", "-"):
            continue
        named = re.match(r"`([\w.]+\.c)`\s*:(.*)", part)
        key = REF_KEY if reference else (named.group(1) if named else "?")
        rest = part if reference or not named else named.group(2)
        out.append(Entry(key, re.findall(r"`([\w.]+)`", rest), cites and cites.group(1)))
    return out


def equation_table(doc: str) -> dict[int, list[Entry]]:
    rows: dict[int, list[Entry]] = {}
    for cells in table(doc_section(doc, "16"), "eq."):
        assert len(cells) == 4 and cells[0].isdigit(), f"malformed row {cells}"
        assert int(cells[0]) not in rows, f"eq. {cells[0]} has two rows"
        rows[int(cells[0])] = entries(cells[2], False) + entries(cells[3], True)
    return rows


def state_tables(doc: str) -> dict[str, list[tuple[str, str, int]]]:
    """Per section ('5', '6'): (state, 'eq' or 'reading', number), in state order."""
    out = {}
    for number in ("5", "6"):
        rows = []
        for cells in table(doc_section(doc, number), "state"):
            reading = re.search(r"reading (\d+)", cells[2])
            kind, value = ("reading", reading.group(1)) if reading else ("eq", cells[2])
            rows.append((cells[0].strip("`").lower(), kind, int(value)))
        out[number] = rows
    return out


# ---------------------------------------------------------------- the checks
def check_rate(where: str, comment: str, kind: str, number: int) -> list[str]:
    found_eqs, found_readings = labels(comment), readings(comment)
    ok = (found_eqs == {number} if kind == "eq"
          else number in found_readings and not found_eqs)
    return [] if ok else [f"{where}: the rate is labelled {comment.strip()!r}, "
                          f"but {DOC} gives {kind} {number}"]


def check_c_rates(root: Path, tables: dict[str, list[tuple[str, str, int]]]) -> list[str]:
    problems = []
    rate = re.compile(r"ydot\[(?:x\.)?(\w+)\]\s*=[^;]*;[ \t]*(?:/\*(.*?)\*/)?")
    for name, sections in STATE_FILES.items():
        expected: dict[str, set[tuple[str, int]]] = {}
        for state, kind, number in (row for section in sections for row in tables[section]):
            expected.setdefault(state, set()).add((kind, number))
        lines = (root / PHYSICS / name).read_text(encoding="utf-8").splitlines()
        for number, line in enumerate(lines, 1):
            match = rate.search(line)
            state = match.group(1).lower() if match else None
            if state not in expected:
                continue
            where = f"{name}:{number}"
            if len(expected[state]) > 1:
                problems.append(f"{where}: sections {sections} disagree on the rate of {state}")
            elif match.group(2) is None:
                problems.append(f"{where}: the rate of {state} has no label")
            else:
                problems += check_rate(where, match.group(2), *next(iter(expected[state])))
    return problems


def check_reference_rates(root: Path, tables: dict[str, list[tuple[str, str, int]]]) -> list[str]:
    """The lists that the rate functions inside a method `rhs` of reference.py return."""
    text = (root / REF).read_text(encoding="utf-8")
    comments = {line: piece for line, piece in py_pieces(text) if piece.startswith("#")}
    by_size = {len(rows): rows for rows in tables.values()}
    problems = []
    for method in ast.walk(ast.parse(text)):
        if not (isinstance(method, ast.FunctionDef) and method.name == "rhs"):
            continue
        for node in ast.walk(method):
            if not (isinstance(node, ast.Return) and isinstance(node.value, ast.List)):
                continue
            rows = by_size.get(len(node.value.elts))
            for element, (state, kind, number) in zip(node.value.elts, rows or [], strict=False):
                comment = comments.get(element.end_lineno, "")
                if labels(comment) or readings(comment):
                    problems += check_rate(f"{Path(REF).name}:{element.end_lineno} ({state})",
                                           comment, kind, number)
    return problems


def check(root: Path) -> list[str]:
    """Every disagreement between the table of docs/model.md and the code."""
    doc = (root / DOC).read_text(encoding="utf-8")
    rows = equation_table(doc)
    modules = read_sources(root)
    items = {int(n) for n in re.findall(r"^(\d+)\. ", doc_section(doc, "12"), re.M)}
    problems = [f"{DOC}: eq. {n} has no row" for n in sorted(REQUIRED - set(rows))]
    claimed: dict[str, set[int]] = {}
    named: set[str] = set()
    for eq, row in rows.items():
        for entry in row:
            module = modules.get(entry.key)
            if module is None or not (module.code or entry.key == REF_KEY):
                problems.append(f"{DOC}, eq. {eq}: no file {entry.key}")
                continue
            named.add(entry.key)
            for function in entry.functions:
                if not defines(module, entry.key, function):
                    problems.append(f"{DOC}, eq. {eq}: {entry.key} defines no {function}")
            if entry.cites is None:
                claimed.setdefault(entry.key, set()).add(eq)
                if eq not in module.labels:
                    problems.append(f"{DOC}, eq. {eq}: {entry.key} never cites eq. {eq}")
                continue
            for n in labels(entry.cites) - set(module.labels):
                problems.append(f"{DOC}, eq. {eq}: {entry.key} never cites eq. {n}")
            for n in readings(entry.cites):
                if n not in module.readings:
                    problems.append(f"{DOC}, eq. {eq}: {entry.key} never cites reading {n}")
                if n not in items:
                    problems.append(f"{DOC}, eq. {eq}: section 12 has no reading {n}")
    for key, module in sorted(modules.items()):
        allowed = claimed.get(key, set()) if key in named else set(rows)
        for eq, places in sorted(module.labels.items()):
            if eq not in allowed:
                problems += [f"{place}: eq. {eq}, which {DOC} does not give for {key}"
                             for place in places]
        for n, places in sorted(module.readings.items()):
            if n not in items:
                problems += [f"{place}: reading {n}, which {DOC} section 12 lacks"
                             for place in places]
    tables = state_tables(doc)
    return problems + check_c_rates(root, tables) + check_reference_rates(root, tables)


# ---------------------------------------------------------------- the tests
@pytest.mark.parametrize(("text", "expected"), [
    ("eq. 4", {4}),
    ("eqs. 21, 22", {21, 22}),
    ("eqs. 23-27", {23, 24, 25, 26, 27}),
    ("(eq. 30)", {30}),
    ("2 sine (eq. 30), 3 direct", {30}),
    ("eqs. 28 and 29", {28, 29}),
    ("as eqs. 21/27 print", {21, 27}),
    ("eq. 23 with eq. 26", {23, 26}),
    ("eqs. 4, 12, 13, and the mass balance of reading 2", {4, 12, 13}),
    ("Equations (20)\u2013(22), (28)", {20, 21, 22, 28}),
    ("eqs. 4 and\n * 23", {4, 23}),
    ("# eqs. 24, 25 (sec. 12.3)", {24, 25}),
    ("the equations as N grows; section 13; freqs. 4", set()),
])
def test_labels_are_parsed(text, expected):
    assert labels(text) == expected
    assert readings("reading 5; (reading 8); section 12 item 6; sec. 12.3; section 13") == {
        3, 5, 6, 8}


def test_the_table_matches_the_code():
    problems = check(REPO)
    assert not problems, "\n".join(problems)


def scratch_copy(tmp_path: Path) -> Path:
    for rel in (DOC, REF):
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(REPO / rel, tmp_path / rel)
    for path in (p for d in C_DIRS for p in (REPO / d).rglob("*.[ch]")):
        (tmp_path / path.relative_to(REPO)).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(path, tmp_path / path.relative_to(REPO))
    return tmp_path


def replace_once(path: Path, old: str, new: str) -> None:
    text = path.read_text(encoding="utf-8")
    assert text.count(old) == 1, f"{path.name} no longer holds {old!r}"
    path.write_text(text.replace(old, new), encoding="utf-8")


def append(path: Path, new: str) -> None:
    path.write_text(path.read_text(encoding="utf-8") + new, encoding="utf-8")

@pytest.mark.parametrize(("mutate", "blamed"), [
    # a number the file implements nowhere
    (lambda r: replace_once(r / PHYSICS / "pam_pipeline.c", "/* eq. 18 */", "/* eq. 16 */"),
     "pam_pipeline.c"),
    (lambda r: replace_once(r / PHYSICS / "pam_valve.c", "/* eq. 30 */", "/* eq. 3 */"),
     "pam_valve.c"),
    (lambda r: append(r / PHYSICS / "pam_valve.h", "/* the sine of eq. 29 */\n"), "pam_valve"),
    (lambda r: append(r / REF, "# the pipeline mass of eq. 17\n"), "reference.py"),
    # a number the file implements, on the wrong rate
    (lambda r: replace_once(r / PHYSICS / "pam_model1.c", "/* eq. 24 */", "/* eq. 25 */"),
     "pam_model1.c"),
    # a wrong cell of the table
    (lambda r: replace_once(r / DOC, "| `pam_valve.c`: `pam_valve_pressure` |",
                            "| `pam_model.c`: `pam_valve_pressure` |"), "pam_model.c"),
    (lambda r: replace_once(r / DOC, "`_System.p_s` |", "`_System.p_sine` |"), "p_sine"),
])
def test_a_wrong_label_fails(tmp_path, mutate, blamed):
    baseline = set(check(REPO))
    root = scratch_copy(tmp_path)
    mutate(root)
    new = set(check(root)) - baseline
    assert any(blamed in problem for problem in new), new


def test_a_wrong_reference_rate_fails(tmp_path):
    root = scratch_copy(tmp_path)
    text = (root / REF).read_text(encoding="utf-8")
    wrong, count = re.subn(r"(cL \* \(GS - GL\),[ \t]*)# eq\. \d+", r"\1# eq. 18", text)
    assert count, "reference.py no longer has the labelled rate cL * (GS - GL)"
    (root / REF).write_text(wrong, encoding="utf-8")
    assert any("(p12)" in problem for problem in set(check(root)) - set(check(REPO)))
