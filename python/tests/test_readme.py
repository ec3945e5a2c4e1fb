"""The top README's code blocks run as written.

Every fenced block of README.md (sh or python) runs verbatim, in order, in a temporary folder that
holds a copy of data/ and a link to this build (the README's paths are build/apps/... and
build/python); a block that exits non-zero fails the test. The quick start's block is left out:
its two commands install, build and run every test, which CI does itself. A cmake block is a
consumer project's lines: it is built against the prefix `P` that the install block wrote, around
a program that includes a public header, and the program is run.
"""
import os
import re
import shlex
import shutil
import subprocess
from pathlib import Path

import pytest

import stylespheres as ss

REPO = Path(__file__).resolve().parents[2]
# The module sits in <build>/python/, so its folder's parent is the build the README's paths name.
BUILD = Path(ss.__file__).resolve().parent.parent
QUICK_START = ["bash scripts/demo.sh", "bash scripts/test.sh"]
LANGUAGES = {"sh", "python", "cmake"}
BLOCK_SECONDS = 300


def code_blocks(markdown):
    """(language, text) of every fenced block, in the order they appear."""
    pattern = re.compile(r"^```([\w+-]*)[ \t]*\n(.*?)^```[ \t]*$", re.M | re.S)
    return [(m.group(1), m.group(2)) for m in pattern.finditer(markdown)]


def commands(text):
    """The block's lines without comments and blank lines."""
    lines = (line.split("#", 1)[0].strip() for line in text.splitlines())
    return [line for line in lines if line]


def is_quick_start(text):
    return commands(text) == QUICK_START


def python_command(text):
    """The interpreter and environment the block's first line names ("# PYTHONPATH=DIR PYTHON")."""
    first = text.splitlines()[0] if text else ""
    words = shlex.split(first.lstrip("#"))
    env = dict(w.split("=", 1) for w in words if "=" in w)
    program = [w for w in words if "=" not in w]
    if not program:
        raise AssertionError(f"the Python block's first line must say how to run it, not {first!r}")
    return program, env


def cmake_consumer(text, cwd):
    """A shell script that builds the cmake block as a project against the prefix P and runs it."""
    project = cwd / "readme_consumer"
    project.mkdir(exist_ok=True)
    (project / "main.cpp").write_text(
        '#include "ss/synth/synth.hpp"\nint main() { ss::synth::Options{}.check(); return 0; }\n'
    )
    (project / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.25)\nproject(readme_consumer LANGUAGES CXX)\n"
        "set(CMAKE_CXX_STANDARD 20)\nadd_executable(app main.cpp)\n" + text
    )
    build = project / "build"
    return (
        f"cmake -S {shlex.quote(str(project))} -B {shlex.quote(str(build))} -DCMAKE_PREFIX_PATH={shlex.quote(str(cwd / 'P'))}"
        f" -DCMAKE_BUILD_TYPE=Release >/dev/null\ncmake --build {shlex.quote(str(build))} >/dev/null\n{shlex.quote(str(build / 'app'))}\n"
    )


def run_block(language, text, cwd):
    """Runs one block in `cwd`; returns the CompletedProcess (returncode, stdout, stderr)."""
    env = dict(os.environ)
    if language == "sh":
        argv = ["bash", "-e", "-o", "pipefail", "-c", text]
    elif language == "python":
        program, extra = python_command(text)
        env.update(extra)
        argv = program + ["-c", text]
    elif language == "cmake":
        argv = ["bash", "-e", "-o", "pipefail", "-c", cmake_consumer(text, Path(cwd))]
    else:
        raise AssertionError(f"a {language!r} block: the test runs sh, python and cmake blocks only")
    return subprocess.run(argv, cwd=cwd, env=env, capture_output=True, text=True, timeout=BLOCK_SECONDS)


def readme_blocks():
    return code_blocks((REPO / "README.md").read_text(encoding="utf-8"))


def workspace(tmp_path):
    """A folder with a copy of the repository's data/ and `build` linked to this build."""
    shutil.copytree(REPO / "data", tmp_path / "data")
    (tmp_path / "build").symlink_to(BUILD, target_is_directory=True)
    return tmp_path


def test_every_block_is_run_except_the_quick_start():
    blocks = readme_blocks()
    languages = [lang for lang, _ in blocks]
    assert set(languages) <= LANGUAGES, f"blocks in {set(languages) - LANGUAGES}: give them a runnable language"
    skipped = [text for _, text in blocks if is_quick_start(text)]
    assert len(skipped) == 1, "the quick start's two commands should be one block of their own"
    assert "python" in languages and languages.count("sh") >= 4
    # a cmake block builds against the prefix an earlier sh block installed
    if "cmake" in languages:
        first_cmake = languages.index("cmake")
        assert any("cmake --install" in t for _, t in blocks[:first_cmake]), "install before the cmake block"


def test_readme_blocks_run_as_written(tmp_path):
    cwd = workspace(tmp_path)
    ran = 0
    for number, (language, text) in enumerate(readme_blocks(), start=1):
        if is_quick_start(text):
            continue
        done = run_block(language, text, cwd)
        assert done.returncode == 0, (
            f"README block {number} ({language}) exited {done.returncode}:\n{text}\n"
            f"stdout:\n{done.stdout[-2000:]}\nstderr:\n{done.stderr[-2000:]}"
        )
        ran += 1
    assert ran >= 5
    # What the blocks say they write is there.
    for name in ["pencil.json", "pencil.png", "pencil_overlay.png", "bunny.png", "bunny_stats.json", "bunny_python.png"]:
        assert (cwd / "out" / name).stat().st_size > 0, name


@pytest.mark.parametrize(
    "language, text",
    [
        ("sh", "true\nfalse\ntrue\n"),
        ("sh", "build/apps/analogy_render/analogy_render --style no_such.json --mesh data/meshes/bunny.obj --out o.png\n"),
        ("python", "# PYTHONPATH=build/python /usr/bin/python3\nimport stylespheres as ss\nss.read_image('none.png')\n"),
    ],
    ids=["false-midway", "app-error", "python-error"],
)
def test_a_failing_block_fails(tmp_path, language, text):
    assert run_block(language, text, workspace(tmp_path)).returncode != 0


def test_blocks_are_found_with_their_languages():
    md = "x\n```sh\necho a\n```\n\n```python\nprint(1)\n```\n```\nplain\n```\n"
    assert code_blocks(md) == [("sh", "echo a\n"), ("python", "print(1)\n"), ("", "plain\n")]
    assert is_quick_start("bash scripts/demo.sh   # a comment\n\nbash scripts/test.sh\n")
    assert not is_quick_start("bash scripts/demo.sh\nbash scripts/test.sh\nls\n")
