"""The layout's rules (docs/architecture.md), checked on the source files.

- Python: the modules of ``casing`` import each other without a cycle, and
  no module imports another's private (underscored) name.
- Rust: ``numerics`` and ``batch`` use no machine; neither machine uses the
  other; the SIMD lane types are named only by the ISA dispatch; and the
  files of the core use each other without a cycle.
- The binding (``rust/python``): its folders mirror the core's; its files
  use each other without a cycle; no machine's folder uses another
  machine's (binding or core); the shared files use no machine.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "python" / "casing"
CORE = ROOT / "rust" / "core"
BINDING = ROOT / "rust" / "python"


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
    assert "numerics::real" in graph["oscillator::kernel_types"]


def test_the_mechanism_model_uses_no_machine_and_its_tasks_not_each_other():
    """``core::mechanism`` (the model every machine shares) uses no machine's
    folder; a task file uses no other task; the binding's mechanism folder uses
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
    binding = binding_graph()
    used = [
        (m, u) for m, uses in binding.items() if m.startswith("python::mechanism") for u in uses
    ]
    assert ("python::mechanism::ops", "core::mechanism::ops") in used
    bad = [f"{m} uses {u}" for m, u in used if re.match(r"core::(oscillator|parallel_drive)\b", u)]
    assert not bad, bad
    modules = python_modules()
    shared = {"casing._casing", "casing._arrays", "casing._display"}
    for name, path in modules.items():
        if name.startswith("casing.mechanism") or name == "casing.machines":
            for used, _ in python_imports(path, modules):
                assert used in shared or used.startswith("casing.mechanism"), (name, used)


# The binding: ``python::<module>`` nodes, with edges to the binding's
# modules and to the core's (``core::<module>``).

MACHINES = ("oscillator", "parallel_drive", "mechanism")
PATH = re.compile(r"\b(?:crate|super|self)(?:::[A-Za-z_0-9]+)+")
USE_ITEM = re.compile(r"\buse\s+([^;]+);")
MOD_ITEM = re.compile(r"^\s*(?:pub(?:\([a-z]+\))?\s+)?mod\s+([a-z_0-9]+)\s*;", re.M)


def module_files(root: Path) -> dict[str, Path]:
    """Module paths (``oscillator::grid``, ``""`` for the root) to files."""
    out = {}
    for path in root.rglob("*.rs"):
        parts = list(path.relative_to(root).with_suffix("").parts)
        if parts[-1] == "mod":
            parts.pop()
        out["::".join(parts)] = path
    return out


def expand_use(tree: str) -> list[str]:
    """The paths of one ``use`` tree: ``a::{b, c::{d, e}}`` gives
    ``a::b``, ``a::c::d``, ``a::c::e`` (renames dropped)."""
    tree = re.sub(r"\s+", "", re.sub(r"\s+as\s+\w+", "", tree))
    if "{" not in tree:
        return [tree]
    head, rest = tree.split("{", 1)
    inner = rest[: rest.rindex("}")]
    items, depth, start = [], 0, 0
    for i, ch in enumerate(inner):
        depth += {"{": 1, "}": -1}.get(ch, 0)
        if ch == "," and depth == 0:
            items.append(inner[start:i])
            start = i + 1
    items.append(inner[start:])
    return [head + p for item in items if item for p in expand_use(item)]


def binding_uses(module: str, path: Path, binding: set[str], core: set[str]) -> set[str]:
    """The binding and core modules one binding file names (``use`` items,
    paths in its code and its ``mod`` children), outside comments and its
    tests."""
    lines = path.read_text(encoding="utf-8").split("#[cfg(test)]\nmod tests")[0].splitlines()
    code = "\n".join(line.split("//")[0] for line in lines)
    here = module.split("::") if module else []
    paths = [p for tree in USE_ITEM.findall(code) for p in expand_use(tree)]
    paths += PATH.findall(USE_ITEM.sub("", code))
    out = {f"python::{'::'.join(here + [m])}" for m in MOD_ITEM.findall(code)}
    for p in paths:
        segs = [s for s in p.split("::") if s]
        if segs[:2] == ["crate", "core"]:
            space, names, segs = "core", core, segs[2:]
        elif segs[:2] == ["crate", "python"]:
            space, names, segs = "python", binding, segs[2:]
        elif segs and segs[0] in ("super", "self"):
            base = list(here)
            while segs and segs[0] in ("super", "self"):
                if segs[0] == "super":
                    base = base[:-1]
                segs = segs[1:]
            space, names, segs = "python", binding, base + segs
        else:
            continue  # another crate (std, pyo3, numpy)
        for k in range(len(segs), -1, -1):
            name = "::".join(segs[:k])
            if name in names:
                if (space, name) != ("python", module):
                    out.add(f"{space}::{name}".rstrip(":"))
                break
    return out


def binding_graph() -> dict[str, set[str]]:
    files = module_files(BINDING)
    binding, core = set(files), set(module_files(CORE))
    return {f"python::{m}".rstrip(":"): binding_uses(m, p, binding, core) for m, p in files.items()}


def folder(node: str) -> str:
    """The first folder of a module below its layer: ``oscillator`` for
    ``python::oscillator::grid`` and ``core::oscillator::grid``."""
    parts = node.split("::")
    return parts[1] if len(parts) > 1 else ""


def test_binding_folders_mirror_the_core():
    """Every folder of the binding is named as a folder of the core, and
    every machine of the core has one."""
    core = {p.name for p in CORE.iterdir() if p.is_dir()}
    binding = {p.name for p in BINDING.iterdir() if p.is_dir()}
    assert binding <= core, binding - core
    assert set(MACHINES) <= binding, set(MACHINES) - binding
    # The machines' folders are registered by the extension module.
    module = (BINDING / "module.rs").read_text(encoding="utf-8")
    for machine in MACHINES:
        assert f"{machine}::register(m)" in module, machine


def test_binding_files_use_each_other_without_a_cycle():
    graph = binding_graph()
    within = {m: {u for u in uses if u.startswith("python")} for m, uses in graph.items()}
    assert find_cycle(within) is None, find_cycle(within)
    # The graph is not empty: the check reads what it should (use lists in
    # braces, sibling and shared files, the core, `mod` children).
    assert "python::oscillator" in graph["python::module"]
    assert "python::oscillator::geometry" in graph["python::oscillator::jacobians"]
    assert "python::convert" in graph["python::oscillator::jacobians"]
    assert "core::oscillator::batched" in graph["python::oscillator::jacobians"]
    assert "python::oscillator::jacobians" in graph["python::oscillator"]
    assert "python::mechanism::call" in graph["python::mechanism::capability_fields"]


def test_binding_machines_use_no_other_machine():
    """A machine's folder of the binding uses no other machine's binding
    folder, nor the core of another machine (the core's shared model,
    ``core::mechanism``, as the core's machines may); the shared files and
    folders (conversions, options, errors, ``out=``, capability, numerics)
    use no machine at all. Only the extension module (``module.rs``) and
    the root ``mod.rs`` name every folder."""
    bad = []
    for module, uses in binding_graph().items():
        if module in ("python", "python::module"):
            continue
        own = folder(module)
        for used in uses:
            other = folder(used)
            if other not in MACHINES or other == own:
                continue
            shared_model = used.startswith("core::") and other == "mechanism"
            if own not in MACHINES or not shared_model:
                bad.append(f"{module} uses {used}")
    assert not bad, bad
