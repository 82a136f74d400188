"""The Python example of docs/python.md runs as printed."""
import re

from conftest import SOURCE


def test_readme_python_example_runs(capsys):
    page = (SOURCE / "docs" / "python.md").read_text()
    [block] = re.findall(r"```python\n(.*?)```", page, re.S)
    exec(compile(block, "docs/python.md", "exec"), {})
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 3 and lines[0].startswith("[") and 0 <= float(lines[2]) <= 1
    # The means it prints show something delivered (random genomes on clustered resources deliver nothing).
    assert any(float(value) > 0 for value in lines[0].strip("[]").split())
