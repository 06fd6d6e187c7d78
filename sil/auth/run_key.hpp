// The run key: the secret that makes a message on the SIL bus believable. One
// key per run, drawn by `detune sim` and handed to its bridge child through an
// inherited pipe (never on the bus, never in the log, never on a command line);
// nodes started by hand read it from a 0600 key file (`detune keygen FILE`).
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace detune::sil {

inline constexpr size_t kRunKeyBytes = 32;  // crypto_auth_KEYBYTES (HMAC-SHA-512-256)
using RunKey = std::array<uint8_t, kRunKeyBytes>;

// A fresh random key (libsodium's CSPRNG).
RunKey generate_run_key();

// Write a new key file: created exclusively (an existing file is refused) with mode 0600.
void write_key_file(const std::string& path, const RunKey& key);

// Read a key file; refuses a file others may read (mode beyond 0600), of the wrong
// size, or that is not a regular file, naming the path and what is wrong.
RunKey read_key_file(const std::string& path);

// Hand-over to a child process: the parent writes the key into a pipe whose read
// end the child inherits as `fd`; the child reads it once and closes the fd.
int key_pipe_for_child(const RunKey& key);  // the read end (close-on-exec: dup2 it into the child)
RunKey read_key_fd(int fd);

}  // namespace detune::sil
