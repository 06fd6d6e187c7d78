// The exporter is Python (pyarrow for Parquet, the mcap package for MCAP: no C++ writer of
// either in the project), so the command line hands over to it. The interpreter is the
// venv's of the checkout this detune was configured from (DETUNE_TOOLS_PYTHON, baked in by
// sil/CMakeLists.txt), and the generated LCM Python types are this build's
// (DETUNE_BUILD_DIR): the exporter decodes the log with the types the binary wrote it with.
#include "cli/export_command.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace detune::cli {
namespace {

// Runs argv[0] with argv, no shell (a log path is never interpreted), and waits for it.
int run_and_wait(std::vector<std::string> args) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t child = fork();
    if (child < 0) throw std::runtime_error(std::string("export: fork: ") + std::strerror(errno));
    if (child == 0) {
        execv(argv[0], argv.data());
        _exit(127);  // exec failed: 127 as a shell says "command not found"
    }
    int status = 0;
    while (waitpid(child, &status, 0) < 0)
        if (errno != EINTR) throw std::runtime_error(std::string("export: waitpid: ") + std::strerror(errno));
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    throw std::runtime_error("export: " + args[0] + " ended by signal " + std::to_string(WTERMSIG(status)));
}

}  // namespace

int cmd_export(const ExportOptions& o) {
    const std::string python = DETUNE_TOOLS_PYTHON;
    if (access(python.c_str(), X_OK) != 0)
        throw std::runtime_error("export needs the tools' Python " + python +
                                 " (the checkout's .venv, fixed when detune was configured), which is missing: "
                                 "run `make setup` (tools/setup.sh) there");
    return run_and_wait({python, "-m", "detune_tools.export", o.log_path, "--format", o.format, "--out", o.out_dir,
                         "--build", DETUNE_BUILD_DIR});
}

}  // namespace detune::cli
