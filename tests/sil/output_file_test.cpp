// OutputFile: an output is under its real name only when complete; a failed
// write, flush or close is an exception naming the file (sil/log/output_file.hpp).
#include "log/output_file.hpp"

#include <catch2/catch.hpp>

#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

using detune::sil::OutputFile;
using detune::sil::write_file_atomically;
namespace fs = std::filesystem;

namespace {

std::string test_dir(const std::string& name) {
    const std::string dir = std::string(DETUNE_TEST_OUT) + "/output-file/" + name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::string contents(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

// A 64 KiB tmpfs mounted on a directory for the duration of a test. CI runs
// the tests as root; a machine where mounting is refused fails the test (the
// full-disk path would otherwise go untested without anyone noticing).
class SmallTmpfs {
  public:
    explicit SmallTmpfs(const std::string& dir) : dir_(dir) {
        if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=64k") != 0) error_ = std::strerror(errno);
    }
    ~SmallTmpfs() {
        if (error_.empty()) ::umount2(dir_.c_str(), MNT_DETACH);
    }
    const std::string& error() const { return error_; }

  private:
    std::string dir_;
    std::string error_;
};

}  // namespace

TEST_CASE("a committed output is under its real name, and only then") {
    const std::string path = test_dir("commit") + "/sub/dir/summary.json";  // parent directories are created
    OutputFile file(path);
    file.write("{\"a\": 1}\n", 9);
    file.flush();
    CHECK_FALSE(fs::exists(path));  // flushed to the .partial file, not yet renamed
    CHECK(contents(OutputFile::partial_path(path)) == "{\"a\": 1}\n");
    file.commit();
    CHECK(contents(path) == "{\"a\": 1}\n");
    CHECK_FALSE(fs::exists(OutputFile::partial_path(path)));
    CHECK(file.bytes_written() == 9);
}

TEST_CASE("an output never committed stays .partial and the previous file is untouched") {
    const std::string path = test_dir("uncommitted") + "/run.lcmlog";
    write_file_atomically(path, "previous complete run\n");
    {
        OutputFile file(path);
        file.write("half a run", 10);
    }  // destroyed without commit: an interrupted run
    CHECK(contents(path) == "previous complete run\n");
    CHECK(contents(OutputFile::partial_path(path)) == "half a run");
}

TEST_CASE("a write to /dev/full fails naming the file") {
    // /dev/full is a character device: written directly (no rename), and the
    // buffered bytes reach it at commit, which must report ENOSPC.
    CHECK_THROWS_WITH(write_file_atomically("/dev/full", "{\"complete\": true}\n"),
                      "/dev/full: write failed after 0 bytes (No space left on device)");
}

TEST_CASE("a full file system fails the write naming the file, and nothing is under the real name") {
    const std::string dir = test_dir("tmpfs");
    SmallTmpfs tmpfs(dir);
    INFO("mount -t tmpfs -o size=64k tmpfs " << dir);
    REQUIRE(tmpfs.error() == "");
    const std::string path = dir + "/run.lcmlog";
    const std::string block(4096, 'x');
    std::string message;
    {
        OutputFile file(path);
        try {
            for (int i = 0; i < 64; ++i) file.write(block.data(), block.size());  // 256 KiB into 64 KiB
            file.commit();
        } catch (const std::runtime_error& e) {
            message = e.what();
        }
    }
    // The first 64 KiB buffer fills the file system exactly or nearly: the
    // failure comes within the second buffer, so "after N bytes" is not fixed.
    CHECK(message.rfind(path + ": write failed after ", 0) == 0);
    CHECK(message.find("(No space left on device)") != std::string::npos);
    CHECK_FALSE(fs::exists(path));
    CHECK(fs::exists(OutputFile::partial_path(path)));
}

TEST_CASE("a directory is not an output file") {
    const std::string dir = test_dir("directory");
    CHECK_THROWS_WITH(OutputFile(dir), dir + ": is a directory, not a file to write");
}

TEST_CASE("a symbolic link to a file keeps being a link, its target is replaced") {
    const std::string dir = test_dir("symlink");
    write_file_atomically(dir + "/target.json", "old\n");
    fs::create_symlink("target.json", dir + "/link.json");
    write_file_atomically(dir + "/link.json", "new\n");
    CHECK(fs::is_symlink(dir + "/link.json"));
    CHECK(contents(dir + "/target.json") == "new\n");
}
