// The emulated bridge computer as a child process: qemu-system-arm -M mps2-an500
// running the PIL image, its UART0 on a Unix socket in a private temporary
// directory. qemu holds the guest until we have connected (wait=on), so the
// target's first line ($PDTN,HEL) is never lost. Started without a shell
// (fork + execvp, killed with its parent); its stderr is quoted in every
// error. Once connected the directory is removed (the socket and the stderr
// file stay open), so even a killed bridge leaves nothing behind; the
// destructor kills and reaps qemu.
#pragma once

#include <string>
#include <sys/types.h>

namespace detune::sil::pil {

struct QemuOptions {
    std::string image;        // the ELF
    int icount_shift = 0;     // -icount shift=: an instruction is 2^shift ns of the target's time
    double timeout_s = 10.0;  // how long to wait for the socket (wall)
};

class QemuProcess {
  public:
    // Throws std::runtime_error naming the image (missing: with `make pil`), qemu's stderr,
    // or what was awaited when a wait timed out.
    explicit QemuProcess(const QemuOptions& options);
    ~QemuProcess();
    QemuProcess(const QemuProcess&) = delete;
    QemuProcess& operator=(const QemuProcess&) = delete;

    // The connected serial socket (a stream: bytes to and from UART0).
    int serial_fd() const { return fd_; }
    // Is qemu still running? (reaps it if not; exit_description() then says how it ended)
    bool running();
    std::string exit_description() const { return exit_; }
    // What qemu wrote on stderr so far (empty if nothing).
    std::string stderr_text() const;

  private:
    void spawn(const QemuOptions& options);
    void connect_serial(double timeout_s);
    void stop();
    void remove_directory();

    std::string dir_, socket_path_, stderr_path_;
    pid_t pid_ = -1;
    int fd_ = -1;
    int stderr_fd_ = -1;  // qemu's stderr, kept open after its file is removed
    std::string exit_;
};

}  // namespace detune::sil::pil
