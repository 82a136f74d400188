"""The README's Python example runs as printed."""
import re

from conftest import SOURCE


def test_readme_python_example_runs(capsys):
    readme = (SOURCE / "README.md").read_text()
    section = readme[readme.index("## Python"):]
    [block] = re.findall(r"```python\n(.*?)```", section[:section.index("\n## ", 1)], re.S)
    exec(compile(block, "README.md (## Python)", "exec"), {})
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 3 and lines[0].startswith("[") and 0 <= float(lines[2]) <= 1
