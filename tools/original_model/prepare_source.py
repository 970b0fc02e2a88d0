"""Prepare the original model's generated source for tools/original_model/build.sh.

Reads the Simulink rapid-accelerator source of Ramadan, Meischein & Reimann's model
(slprj/raccel/ramadan_2021/ in the authors' repository, from a clone or a bare git directory)
into BUILD_DIR, and writes from it what the run time needs:
  model_k.c          the model source without its MathWorks infrastructure (logging, SimState,
                     registration): the functions the run time calls and their helpers stay
  init_statements.inc the start-up assignments the registration made (non-finite parameter
                     values, the zero-crossing states' "uninitialized" marks)
  offsets.c          a program printing each field's offset in rtP, rtB and rtX (names.txt)

usage: prepare_source.py AUTHORS_REPO BUILD_DIR
Nothing of the authors' is written outside BUILD_DIR.
"""
from __future__ import annotations

import pathlib
import re
import subprocess
import sys

SRC = "slprj/raccel/ramadan_2021"
DROP_FUNCTIONS = re.compile(r"^(mr_ramadan_2021_.*|raccel.*|MdlInitializeSizes|MdlInitializeSampleTimes|MdlTerminate"
                            r"|MdlZeroCrossings|MdlProjection)$")
DROP_INCLUDES = ("rt_logging_mmi.h", "ramadan_2021_capi.h", "slsv_diagnostic", "slsa_sim_engine", "ramadan_2021_dt.h")


def read_sources(repo: pathlib.Path, out: pathlib.Path) -> None:
    """Copy the generated .c and .h files into ``out`` (from a work tree or a bare git dir)."""
    tree = repo / SRC
    if tree.is_dir():
        for f in tree.iterdir():
            if f.suffix in (".c", ".h"):
                (out / f.name).write_bytes(f.read_bytes())
        return
    names = subprocess.run(["git", f"--git-dir={repo}", "ls-tree", "--name-only", f"HEAD:{SRC}"],
                           check=True, capture_output=True, text=True).stdout.split()
    for n in names:
        if n.endswith((".c", ".h")):
            data = subprocess.run(["git", f"--git-dir={repo}", "show", f"HEAD:{SRC}/{n}"], check=True,
                                  capture_output=True).stdout
            (out / n).write_bytes(data)


def items(src: str):
    """Top-level items of C source: ('pp', directive), ('block', text ending in a brace at depth
    0), ('decl', text ending in ';' at depth 0), ('tail', rest)."""
    i, n, start, depth, in_str = 0, len(src), 0, 0, None
    out = []
    while i < n:
        c = src[i]
        if in_str:
            if c == "\\":
                i += 2
                continue
            if c == in_str:
                in_str = None
        elif c in "\"'":
            in_str = c
        elif c == "#" and depth == 0 and (i == 0 or src[i - 1] == "\n"):
            j = src.find("\n", i)
            while src[j - 1] == "\\":
                j = src.find("\n", j + 1)
            out.append(("pp", src[start:i]))
            out.append(("pp", src[i:j + 1]))
            start = i = j + 1
            continue
        elif c == "{":
            depth += 1
        elif c == "}":
            depth -= 1
            if depth == 0:
                out.append(("block", src[start:i + 1]))
                start = i + 1
        elif c == ";" and depth == 0:
            out.append(("decl", src[start:i + 1]))
            start = i + 1
        i += 1
    out.append(("tail", src[start:]))
    return out


def function_name(text: str) -> str | None:
    m = re.search(r"([A-Za-z_][A-Za-z0-9_]*)\s*\([^;{]*\)\s*\{", text)
    return m.group(1) if m else None


def struct_fields(header: str, name: str, tagged: bool = False) -> list[str]:
    s = re.sub(r"\s+", " ", header)
    if tagged:
        i = s.find("struct P_ {")
        body = s[i + len("struct P_ {"):s.find("} ;", i)]
    else:
        i = s.find("} %s ;" % name)
        body = s[s.rfind("typedef struct {", 0, i) + len("typedef struct {"):i]
    fields = []
    for decl in body.split(";"):
        m = re.match(r"\s*(.+?) ([A-Za-z_0-9]+)( \[ (\d+) \])?\s*$", decl)
        if m:
            fields.append(m.group(2))
    return fields


def main(argv: list[str]) -> int:
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    repo, out = pathlib.Path(argv[1]), pathlib.Path(argv[2])
    out.mkdir(parents=True, exist_ok=True)
    read_sources(repo, out)
    if not (out / "ramadan_2021.c").exists():
        print(f"prepare_source: no {SRC}/ramadan_2021.c in {repo}", file=sys.stderr)
        return 1
    src = (out / "ramadan_2021.c").read_text()
    kept, init = [], []
    for kind, text in items(src):
        if kind == "block":
            name = function_name(text)
            if name == "raccel_register_model":
                flat = re.sub(r"\s+", " ", text)
                init += re.findall(r"rtP \. [^;]*;", flat)
                init += re.findall(r"rtPrevZCX \. [A-Za-z0-9_]+(?: \[ \d+ \])? = UNINITIALIZED_ZCSIG ;", flat)
            if name and DROP_FUNCTIONS.match(name):
                continue
        if kind == "pp" and "#include" in text and any(h in text for h in DROP_INCLUDES):
            continue
        if kind == "decl" and ("rt_ToWks" in text or "rtwCAPI" in text or "gblInport" in text):
            continue
        kept.append(text)
    txt = "".join(kept)
    # a logging structure initialized inside MdlStart, whose type the run time does not have
    txt = re.sub(r"static\s+RTWLogSignalInfo\s+rt_ToWksSignalInfo\s*=\s*\{(?:[^{}]|\{[^{}]*\})*\}\s*;", "", txt)
    (out / "model_k.c").write_text(txt)
    (out / "init_statements.inc").write_text("\n".join(init) + "\n")
    header = (out / "ramadan_2021.h").read_text()
    lines = ['#include "mwstub.h"', '#include "ramadan_2021.h"', "#include <stddef.h>", "int main(void) {"]
    for st, fields in (("P", struct_fields(header, "P", tagged=True)), ("B", struct_fields(header, "B")),
                       ("X", struct_fields(header, "X"))):
        for f in fields:
            lines.append(f'printf("{st} {f} %zu %zu\\n", offsetof({st}, {f}), sizeof((({st} *)0)->{f}));')
    lines += ["return 0; }"]
    (out / "offsets.c").write_text("\n".join(lines) + "\n")
    print(f"prepare_source: {len(init)} start-up assignments, model source {len(txt)} bytes in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
