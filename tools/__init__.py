"""detune_tools: the Python tools of Detune (tools/pyproject.toml). Each module is one tool,
run as `python -m detune_tools.<tool>`; the modules import each other as
`from detune_tools import <tool>`."""
