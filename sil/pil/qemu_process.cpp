#include "pil/qemu_process.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <sys/prctl.h>
#include <stdexcept>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace detune::sil::pil {
namespace {

std::string private_directory() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/detune-pil-XXXXXX";
    std::vector<char> buffer(pattern.begin(), pattern.end());
    buffer.push_back('\0');
    if (mkdtemp(buffer.data()) == nullptr)
        throw std::runtime_error("bridge.target = \"qemu\": cannot make a private directory " + pattern + ": " +
                                 std::strerror(errno));
    return std::string(buffer.data());
}

std::string describe_wait_status(int status) {
    if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
    if (WIFSIGNALED(status)) return std::string("killed by signal ") + strsignal(WTERMSIG(status));
    return "stopped";
}

}  // namespace

QemuProcess::QemuProcess(const QemuOptions& options) {
    struct stat st {};
    if (stat(options.image.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
        throw std::runtime_error("bridge.target = \"qemu\": the PIL image " + options.image +
                                 " is missing (build it with `make pil`, or set bridge.qemu.image)");
    dir_ = private_directory();
    socket_path_ = dir_ + "/uart0.sock";
    stderr_path_ = dir_ + "/qemu.stderr";
    try {
        spawn(options);
        connect_serial(options.timeout_s);
        remove_directory();  // connected: nothing is left behind, whatever becomes of us
    } catch (...) {
        stop();
        throw;
    }
}

QemuProcess::~QemuProcess() {
    stop();
}

// fork + exec rather than posix_spawn: the child asks to be killed when its parent dies
// (PR_SET_PDEATHSIG), so a bridge killed by SIGKILL (a bridge_process fault) leaves no qemu
// behind. An exec that fails reports its errno through a close-on-exec pipe.
void QemuProcess::spawn(const QemuOptions& options) {
    const std::vector<std::string> args = {"qemu-system-arm",
                                           "-M",
                                           "mps2-an500",
                                           "-nographic",
                                           "-monitor",
                                           "none",
                                           "-semihosting",
                                           "-icount",
                                           "shift=" + std::to_string(options.icount_shift),
                                           "-kernel",
                                           options.image,
                                           "-chardev",
                                           "socket,id=uart,path=" + socket_path_ + ",server=on,wait=on",
                                           "-serial",
                                           "chardev:uart"};
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    int report[2];
    if (pipe2(report, O_CLOEXEC) != 0)
        throw std::runtime_error(std::string("bridge.target = \"qemu\": pipe: ") + std::strerror(errno));
    const pid_t parent = getpid();
    const int err_fd = ::open(stderr_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    stderr_fd_ = ::open(stderr_path_.c_str(), O_RDONLY | O_CLOEXEC);  // read through it once the file is unlinked
    const int null_fd = ::open("/dev/null", O_RDWR | O_CLOEXEC);
    if (err_fd < 0 || stderr_fd_ < 0 || null_fd < 0) {
        const int e = errno;  // the failed open's (the opens before it succeeded)
        const std::string what = err_fd < 0 || stderr_fd_ < 0 ? "qemu's stderr file " + stderr_path_ : "/dev/null";
        for (const int fd : {err_fd, stderr_fd_, null_fd, report[0], report[1]})
            if (fd >= 0) ::close(fd);
        stderr_fd_ = -1;
        throw std::runtime_error("bridge.target = \"qemu\": cannot open " + what + ": " + std::strerror(e));
    }
    pid_ = fork();
    if (pid_ == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (getppid() != parent) _exit(127);  // the parent died before prctl
        if (dup2(null_fd, 0) >= 0 && dup2(null_fd, 1) >= 0 && dup2(err_fd, 2) >= 0) execvp(argv[0], argv.data());
        const int e = errno;
        (void)!write(report[1], &e, sizeof e);
        _exit(127);
    }
    const int fork_errno = errno;
    ::close(report[1]);
    ::close(err_fd);
    ::close(null_fd);
    int exec_errno = 0;
    const bool exec_failed = pid_ > 0 && ::read(report[0], &exec_errno, sizeof exec_errno) == sizeof exec_errno;
    ::close(report[0]);
    if (pid_ < 0 || exec_failed)
        throw std::runtime_error("bridge.target = \"qemu\": cannot start qemu-system-arm (" +
                                 std::string(std::strerror(pid_ < 0 ? fork_errno : exec_errno)) +
                                 "; tools/setup.sh installs it)");
}

// qemu makes the socket when it is ready; we connect as soon as it is there.
void QemuProcess::connect_serial(double timeout_s) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    if (socket_path_.size() >= sizeof address.sun_path)
        throw std::runtime_error("bridge.target = \"qemu\": socket path too long: " + socket_path_);
    std::memcpy(address.sun_path, socket_path_.c_str(), socket_path_.size() + 1);
    while (true) {
        if (!running())
            throw std::runtime_error("bridge.target = \"qemu\": qemu-system-arm " + exit_ +
                                     " before its serial socket opened; its stderr: " + stderr_text());
        fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
        if (fd_ < 0) throw std::runtime_error(std::string("bridge.target = \"qemu\": socket: ") + std::strerror(errno));
        if (::connect(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0) return;
        ::close(fd_);
        fd_ = -1;
        if (std::chrono::steady_clock::now() > deadline)
            throw std::runtime_error("bridge.target = \"qemu\": qemu's serial socket " + socket_path_ +
                                     " did not open within run.command_timeout (" + std::to_string(timeout_s) +
                                     " s); qemu's stderr: " + stderr_text());
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
}

bool QemuProcess::running() {
    if (pid_ < 0) return false;
    int status = 0;
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == 0) return true;
    exit_ = r == pid_ ? describe_wait_status(status) : "vanished";
    pid_ = -1;
    return false;
}

std::string QemuProcess::stderr_text() const {
    std::string text;
    char buffer[4096];
    for (off_t offset = 0; stderr_fd_ >= 0 && text.size() < 65536;) {
        const ssize_t n = ::pread(stderr_fd_, buffer, sizeof buffer, offset);
        if (n <= 0) break;
        text.append(buffer, static_cast<size_t>(n));
        offset += n;
    }
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    return text.empty() ? "(nothing)" : text;
}

void QemuProcess::remove_directory() {
    if (dir_.empty()) return;
    ::unlink(socket_path_.c_str());
    ::unlink(stderr_path_.c_str());
    ::rmdir(dir_.c_str());
    dir_.clear();
}

// Kill, reap, and leave nothing behind in the temporary directory.
void QemuProcess::stop() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    if (pid_ > 0) {
        ::kill(pid_, SIGKILL);
        int status = 0;
        while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
        }
        pid_ = -1;
    }
    remove_directory();
    if (stderr_fd_ >= 0) ::close(stderr_fd_);
    stderr_fd_ = -1;
}

}  // namespace detune::sil::pil
