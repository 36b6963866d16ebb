"""The fingerprint of the code and data a run's outcome depends on.

`code_fingerprint(*files)` is a short sha256 over

- the Python version (major, minor: its syntax trees are what is hashed);
- every module of the package but the front ends (`FRONT_ENDS`: command lines, plots,
  benchmarks, the campaign's driver), each as its syntax tree with docstrings dropped
  (``ast.dump``): an edit to a docstring or a comment leaves it as it is, an edit to code
  changes it;
- the shipped specs and network files (``specs/``, ``sumo_net/``, byte for byte);
- the bytes of any further files given (a user's net and its parking file).

A long campaign (`courteous.stress`) records it, and resumes only on the same fingerprint:
the runs of one campaign are runs of one code. Each run checks the files it is about to
run against the campaign's with `source_digest`, the same files byte for byte (a few ms,
where the fingerprint takes a second or two), so that code changed on disk during a
campaign is caught at the run it would have changed. `tests/test_fingerprint.py` checks
that a run in the fake world and one in SUMO load no front-end module.
"""

from __future__ import annotations

import ast
import hashlib
import sys
from importlib.resources import files
from pathlib import Path

#: the package's front-end modules, dotted below ``courteous`` (a name ending in ``.`` is a
#: subpackage, all of it): no run imports them, so they cannot change a run's outcome
FRONT_ENDS = ("__main__", "animate", "api", "attach", "bench", "benches.", "disturb", "fig6",
              "fingerprint", "net", "plots", "plugin", "render", "run", "scenes", "stress",
              "sweep", "synth", "policy.__main__", "policy.draw", "road.__main__",
              "road.draw")

#: shipped data folders hashed byte for byte (their README files and pictures excluded)
DATA_DIRS = ("specs", "sumo_net")
_DATA_SKIP = (".md", ".png", ".svg", ".gif", ".mp4")


def front_end(dotted: str) -> bool:
    """Return whether module `dotted` (below ``courteous``) is one of `FRONT_ENDS`."""
    return any(dotted.startswith(f) if f.endswith(".") else dotted == f for f in FRONT_ENDS)


def _strip_docstrings(tree: ast.AST) -> ast.AST:
    """Drop the docstring of every module, class and function of `tree` (in place)."""
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(
                    getattr(body[0], "value", None), ast.Constant) and isinstance(
                    body[0].value.value, str):
                node.body = body[1:] or [ast.Pass()]
    return tree


def run_modules() -> list[tuple[str, Path]]:
    """Return (dotted name below ``courteous``, file) of every module the fingerprint
    covers, sorted by name."""
    root = Path(str(files("courteous")))
    out = []
    for p in root.rglob("*.py"):
        rel = p.relative_to(root).with_suffix("")
        if "__pycache__" in rel.parts:
            continue
        dotted = ".".join(rel.parts)
        if not front_end(dotted):
            out.append((dotted, p))
    return sorted(out)


def _data_files() -> list[tuple[str, Path]]:
    """Return (name below the package's data folder, file) of the shipped data hashed."""
    data = Path(str(files("courteous") / "data"))
    out = []
    for d in DATA_DIRS:
        base = data / d
        for p in sorted(base.rglob("*")) if base.is_dir() else []:
            if p.is_file() and p.suffix not in _DATA_SKIP and "__pycache__" not in p.parts:
                out.append((str(p.relative_to(data)), p))
    return out


def _extra(h, extra: tuple[str | Path, ...]) -> None:
    for f in extra:
        p = Path(f)
        h.update(b"extra\0" + (p.read_bytes() if p.is_file() else str(p).encode()) + b"\0")


def code_fingerprint(*extra: str | Path) -> str:
    """Return a 16-hex-digit sha256 of the code and data a run depends on (module doc)
    and of the files `extra` (a missing one hashes as its name)."""
    h = hashlib.sha256(f"python {sys.version_info[0]}.{sys.version_info[1]}\0".encode())
    for dotted, p in run_modules():
        h.update(dotted.encode() + b"\0")
        src = p.read_bytes()
        try:
            h.update(ast.dump(_strip_docstrings(ast.parse(src))).encode())
        except SyntaxError:
            h.update(src)
        h.update(b"\0")
    for name, p in _data_files():
        h.update(name.encode() + b"\0" + p.read_bytes() + b"\0")
    _extra(h, extra)
    return h.hexdigest()[:16]


def source_digest(*extra: str | Path) -> str:
    """Return a sha256 of the same files as `code_fingerprint`, byte for byte (docstrings
    and comments included; a few ms): equal digests mean equal fingerprints."""
    h = hashlib.sha256(f"python {sys.version_info[0]}.{sys.version_info[1]}\0".encode())
    for name, p in [*run_modules(), *_data_files()]:
        h.update(name.encode() + b"\0" + p.read_bytes() + b"\0")
    _extra(h, extra)
    return h.hexdigest()
