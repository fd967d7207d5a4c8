"""The layout's rules (docs/architecture.md), checked on the source files.

- Python: the modules of ``casing`` import each other without a cycle, and
  no module imports another's private (underscored) name.
- Rust: ``numerics`` and ``batch`` use no machine; neither machine uses the
  other; the SIMD lane types are named only by the ISA dispatch; and the
  files of the core use each other without a cycle.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "python" / "casing"
CORE = ROOT / "rust" / "core"


def python_modules() -> dict[str, Path]:
    out = {}
    for path in PACKAGE.rglob("*.py"):
        parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    # The native extension: a module with no imports of its own.
    out["casing._casing"] = PACKAGE / "_casing.pyi"
    return out


def python_imports(path: Path, modules: dict[str, Path]) -> list[tuple[str, str]]:
    """``(module, name)`` for every casing import in the file (any depth);
    ``name`` is the imported name for ``from m import name``, else ``""``."""
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out += [(a.name, "") for a in node.names if a.name.split(".")[0] == "casing"]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            if node.module.split(".")[0] != "casing":
                continue
            for a in node.names:
                sub = f"{node.module}.{a.name}"
                out.append((sub, "") if sub in modules else (node.module, a.name))
    return out


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(n: str) -> list[str] | None:
        state[n] = 1
        stack.append(n)
        for m in sorted(graph.get(n, ())):
            if state.get(m) == 1:
                return stack[stack.index(m) :] + [m]
            if m not in state and (c := visit(m)):
                return c
        stack.pop()
        state[n] = 2
        return None

    for n in sorted(graph):
        if n not in state and (c := visit(n)):
            return c
    return None


def test_python_modules_import_without_a_cycle():
    modules = python_modules()
    graph: dict[str, set[str]] = {m: set() for m in modules}
    for module, path in modules.items():
        if path.suffix == ".pyi":
            continue
        for target, _ in python_imports(path, modules):
            # An edge to a package (its __init__) counts like any other.
            if target in modules and target != module:
                graph[module].add(target)
    assert find_cycle(graph) is None, find_cycle(graph)


def test_no_private_name_is_imported_across_modules():
    modules = python_modules()
    # The native module is private to the package; every wrapper imports it.
    allowed = {"_casing", "_arrays", "_memory", "_display", "_out"}
    bad = []
    for module, path in modules.items():
        if path.suffix == ".pyi":
            continue
        for target, name in python_imports(path, modules):
            last = target.rsplit(".", 1)[-1]
            private_module = last.startswith("_") and last not in allowed
            private_name = name.startswith("_") and name not in allowed
            if private_module or private_name:
                bad.append(f"{module}: {target} {name}".strip())
    assert not bad, bad


USE = re.compile(r"\b(?:crate::core|super)(?:::[a-z_0-9]+)+")


def rust_files() -> dict[str, Path]:
    """Core module paths (``oscillator::grid``) to files."""
    out = {}
    for path in CORE.rglob("*.rs"):
        parts = list(path.relative_to(CORE).with_suffix("").parts)
        if parts[-1] == "mod":
            parts.pop()
        out["::".join(parts)] = path
    return out


def rust_uses(module: str, path: Path, files: dict[str, Path]) -> set[str]:
    """The core modules this file names, outside comments and its tests."""
    text = path.read_text(encoding="utf-8").split("#[cfg(test)]\nmod tests")[0]
    code = "\n".join(line.split("//")[0] for line in text.splitlines())
    here = module.split("::") if module else []
    out = set()
    for m in USE.finditer(code):
        segs = m.group(0).split("::")
        if segs[0] == "crate":
            segs = segs[2:]
        else:
            ups = 0
            while segs and segs[0] == "super":
                segs, ups = segs[1:], ups + 1
            segs = here[: len(here) - ups] + segs
        # the longest prefix that is a module of its own file
        for k in range(len(segs), 0, -1):
            name = "::".join(segs[:k])
            if name in files:
                if name != module:
                    out.add(name)
                break
    return out


def rust_graph() -> dict[str, set[str]]:
    files = rust_files()
    return {m: rust_uses(m, p, files) for m, p in files.items()}


def top(module: str) -> str:
    return module.split("::")[0]


def test_shared_code_uses_no_machine_and_machines_not_each_other():
    machines = {"oscillator", "parallel_drive"}
    bad = []
    for module, uses in rust_graph().items():
        for used in uses:
            if top(used) in machines and top(used) != top(module):
                bad.append(f"{module} uses {used}")
    assert not bad, bad


def test_only_the_dispatch_names_the_simd_types():
    def code(p: Path) -> str:
        lines = p.read_text(encoding="utf-8").splitlines()
        return "\n".join(line.split("//")[0] for line in lines)

    users = sorted(
        str(p.relative_to(ROOT))
        for p in CORE.rglob("*.rs")
        if re.search(r"\bsimd::|F64x(4|8|16)\b", code(p)) and p.name != "simd.rs"
    )
    assert users == ["rust/core/numerics/dispatch.rs"], users
    mod = (CORE / "numerics" / "mod.rs").read_text(encoding="utf-8")
    assert re.search(r"^mod simd;", mod, re.M), "the SIMD module must stay private"


def test_core_files_use_each_other_without_a_cycle():
    graph = rust_graph()
    # mod.rs files re-export their children; edges into a folder's mod.rs
    # from its own children are the only back-edges allowed.
    pruned = {m: {u for u in uses if not m.startswith(u + "::")} for m, uses in graph.items() if m}
    assert find_cycle(pruned) is None, find_cycle(pruned)
    # The graph is not empty: the check reads what it should.
    assert "oscillator::fields" in graph["oscillator::grid_out"]
    assert "numerics::real" in graph["oscillator::measures"]


def test_the_mechanism_model_uses_no_machine_and_its_tasks_not_each_other():
    """``core::mechanism`` (the model every machine shares) uses no machine's
    folder; a task file uses no other task; the binding's mechanism file uses
    no machine's core; and in Python ``casing.mechanism`` and
    ``casing.machines`` import none of the oscillator's modules."""
    graph = rust_graph()
    machines = {"oscillator", "parallel_drive"}
    bad = [
        f"{m} uses {u}"
        for m, uses in graph.items()
        if top(m) == "mechanism"
        for u in uses
        if top(u) in machines
        or (m.startswith("mechanism::tasks::") and u.startswith("mechanism::tasks::") and u != m)
    ]
    assert not bad, bad
    assert "mechanism::kernel" in graph["mechanism::ops"]
    binding = (ROOT / "rust" / "python" / "mechanism.rs").read_text(encoding="utf-8")
    assert not re.search(r"core::(oscillator|parallel_drive)", binding)
    modules = python_modules()
    shared = {"casing._casing", "casing._arrays", "casing._display"}
    for name, path in modules.items():
        if name.startswith("casing.mechanism") or name == "casing.machines":
            for used, _ in python_imports(path, modules):
                assert used in shared or used.startswith("casing.mechanism"), (name, used)
