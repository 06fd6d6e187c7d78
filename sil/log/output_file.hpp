// An output file that is complete or says it is not.
//
// The bytes go to `<path>.partial` beside the destination; commit() flushes,
// fsyncs and closes it (every step checked) and only then renames it onto
// `<path>`. So a reader never finds a half-written file under the real name:
// a run that fails or is killed leaves `<path>.partial` (visible, and named so)
// and, if `<path>` existed, the previous complete file untouched.
//
// A destination that exists and is not a regular file (/dev/full, /dev/stdout,
// a FIFO, a terminal) cannot be renamed onto: it is written directly, every
// write and the final close checked, so that `--summary /dev/full` fails.
//
// Every failure is a std::runtime_error whose message starts with the
// destination path and says what failed and why (strerror: "No space left on
// device", "Input/output error", ...).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace detune::sil {

class OutputFile {
  public:
    // Creates the parent directories and opens the temporary file (or the
    // non-regular destination itself).
    explicit OutputFile(const std::string& path);
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;
    // Not committed: closes and leaves `<path>.partial` (never under the real name).
    ~OutputFile();

    void write(const void* data, size_t size);
    // Write what is buffered to the operating system (checked); no fsync.
    void flush();
    // flush + fsync + close (all checked), then rename onto path() and fsync
    // the directory so that the rename survives a crash too.
    void commit();

    const std::string& path() const { return path_; }
    // Where the bytes are until commit(): `<path>.partial`, or path() itself
    // for a destination that is not a regular file.
    const std::string& writing_path() const { return writing_path_; }
    bool committed() const { return committed_; }
    uint64_t bytes_written() const { return bytes_written_; }

    // The name an uncommitted output is left under.
    static std::string partial_path(const std::string& path) { return path + ".partial"; }

  private:
    [[noreturn]] void fail(const std::string& what, int error_number);
    void write_all(const uint8_t* data, size_t size);
    void close_checked();

    std::string path_;          // the destination
    std::string writing_path_;  // the file being written
    bool direct_ = false;       // destination is not a regular file: no rename
    int fd_ = -1;
    std::vector<uint8_t> buffer_;
    bool committed_ = false;
    bool failed_ = false;  // a write failed: nothing more is written, commit() refuses
    uint64_t bytes_written_ = 0;
};

// One-shot: the whole text through an OutputFile, committed (e.g. summary.json).
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace detune::sil
