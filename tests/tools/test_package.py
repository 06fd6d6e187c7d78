"""tools/ is the importable package detune_tools (tools/pyproject.toml, installed into .venv
by tools/setup.sh): every tool imports as detune_tools.<tool> and runs as
`python -m detune_tools.<tool>`, and no tool or test edits sys.path to find another.

by hand: .venv/bin/python tests/tools/test_package.py
"""
import glob
import importlib
import os
import re
import subprocess
import sys
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TOOLS = sorted(os.path.basename(p)[:-3] for p in glob.glob(os.path.join(REPO, "tools", "*.py"))
               if not p.endswith("__init__.py"))


class Package(unittest.TestCase):
    def test_every_tool_imports_from_the_package_in_this_checkout(self):
        self.assertTrue({"detune_log", "export", "plot_run", "sweep"} <= set(TOOLS), TOOLS)
        for tool in TOOLS:
            module = importlib.import_module(f"detune_tools.{tool}")
            self.assertEqual(module.__file__, os.path.join(REPO, "tools", f"{tool}.py"), tool)

    def test_no_sys_path_edits(self):
        sources = glob.glob(os.path.join(REPO, "tools", "*.py")) + glob.glob(os.path.join(REPO, "tests", "tools", "*.py"))
        edits = []
        for path in sources:
            with open(path) as f:
                edits += [f"{os.path.relpath(path, REPO)}:{n}" for n, line in enumerate(f, 1)
                          if re.search(r"sys\.path\.(insert|append)\(", line)]
        self.assertEqual(edits, [])

    def test_tools_run_with_python_m(self):
        for tool in ("plot_run", "sweep", "export", "detune_log"):
            p = subprocess.run([sys.executable, "-m", f"detune_tools.{tool}", "--help"], capture_output=True,
                               text=True, cwd="/")  # not the repository: the installed package, not a folder
            self.assertEqual(p.returncode, 0, tool + ": " + p.stderr)
            self.assertTrue(p.stdout.startswith("usage: "), tool)


if __name__ == "__main__":
    unittest.main()
