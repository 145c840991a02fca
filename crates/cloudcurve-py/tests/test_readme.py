"""The README's Python example, run exactly as written.

Also a script: `python tests/test_readme.py` prints the block and runs it in a temporary
directory (what .ci/run does after the tests)."""

import os
import pathlib
import re
import tempfile

README = pathlib.Path(__file__).resolve().parents[3] / "README.md"


def readme_python_block():
    """The first ```python block of the README's "## Python" section."""
    text = README.read_text()
    section = text.split("\n## Python\n", 1)[1].split("\n## ", 1)[0]
    match = re.search(r"```python\n(.*?)```", section, re.S)
    assert match, "no python block in the README's Python section"
    return match.group(1)


def run_block(directory):
    code = readme_python_block()
    cwd = os.getcwd()
    os.chdir(directory)
    try:
        namespace = {"__name__": "readme"}
        exec(compile(code, str(README), "exec"), namespace)
    finally:
        os.chdir(cwd)
    return namespace


def test_readme_example_runs(tmp_path):
    block = readme_python_block()
    assert 3 <= len(block.strip().splitlines()) <= 6
    ns = run_block(tmp_path)
    assert ns["xy"].shape == (10, 2)
    assert (tmp_path / "spiral.json").read_text() == ns["rec"].to_json()


if __name__ == "__main__":
    print(readme_python_block())
    with tempfile.TemporaryDirectory() as d:
        ns = run_block(d)
        print(f"README example ran: {ns['rec']!r}, wrote {os.path.getsize(os.path.join(d, 'spiral.json'))} bytes of JSON")
