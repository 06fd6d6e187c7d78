// `detune export LOG --format csv|parquet|mcap --out DIR`: runs the tools package's
// exporter (tools/export.py, python -m detune_tools.export) with the project venv's Python.
#pragma once

#include <string>

namespace detune::cli {

struct ExportOptions {
    std::string log_path, format, out_dir;
};

// The exporter's exit status (0 written, 1 refused with its message on stderr); a missing
// Python is refused here (std::runtime_error naming the path and the fix).
int cmd_export(const ExportOptions& o);

}  // namespace detune::cli
