// Message authentication of the SIL bus (sil/auth/authenticator.hpp): a tag
// under the run key over channel, header and payload; replays and messages from
// before a node started refused; the key file's mode enforced.
#include "auth/authenticator.hpp"
#include "auth/run_key.hpp"

#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

using namespace detune::sil;

namespace {
AuthVerdict open_copy(Authenticator& a, const std::string& channel, const std::vector<uint8_t>& sealed,
                      std::vector<uint8_t>* payload_out = nullptr) {
    const uint8_t* p = nullptr;
    size_t n = 0;
    const AuthVerdict v = a.open(channel, sealed.data(), sealed.size(), p, n);
    if (v == AuthVerdict::Accepted && payload_out) payload_out->assign(p, p + n);
    return v;
}
}  // namespace

TEST_CASE("authenticator: genuine messages pass once, everything else is refused by reason") {
    const RunKey key = generate_run_key();
    Authenticator plant(key), bridge(key), stranger(generate_run_key());
    const std::vector<uint8_t> payload{1, 2, 3, 4, 5};
    std::vector<uint8_t> sealed;
    plant.seal("SIM_TICK", payload.data(), payload.size(), sealed);
    CHECK(sealed.size() == payload.size() + Authenticator::kOverheadBytes);  // 28 + 32 bytes

    std::vector<uint8_t> got;
    CHECK(open_copy(bridge, "SIM_TICK", sealed, &got) == AuthVerdict::Accepted);
    CHECK(got == payload);
    CHECK(open_copy(bridge, "SIM_TICK", sealed) == AuthVerdict::Replayed);   // the same again
    CHECK(open_copy(plant, "SIM_TICK", sealed) == AuthVerdict::OwnMessage);  // looped back to its sender
    CHECK(open_copy(bridge, "BRIDGE_CMD", sealed) == AuthVerdict::BadMac);   // moved to another channel

    for (size_t i = 0; i < sealed.size(); ++i) {  // any one bit flipped anywhere
        auto flipped = sealed;
        flipped[i] ^= 0x10;
        const AuthVerdict v = open_copy(bridge, "SIM_TICK", flipped);
        INFO("byte " << i);
        CHECK((v == AuthVerdict::BadMac || v == AuthVerdict::Unauthenticated));  // magic bytes: no envelope
    }
    CHECK(open_copy(bridge, "SIM_TICK", payload) == AuthVerdict::Unauthenticated);  // bare LCM
    std::vector<uint8_t> foreign;
    stranger.seal("SIM_TICK", payload.data(), payload.size(), foreign);
    CHECK(open_copy(bridge, "SIM_TICK", foreign) == AuthVerdict::BadMac);  // another run's key
}

TEST_CASE("authenticator: older messages of a sender and messages from before a restart are refused") {
    const RunKey key = generate_run_key();
    Authenticator plant(key), bridge(key);
    const uint8_t b = 7;
    std::vector<uint8_t> first, second;
    plant.seal("SENSOR_MRU", &b, 1, first);
    plant.seal("SENSOR_MRU", &b, 1, second);
    CHECK(open_copy(bridge, "SENSOR_MRU", second) == AuthVerdict::Accepted);
    CHECK(open_copy(bridge, "SENSOR_MRU", first) == AuthVerdict::Replayed);  // counter below the last seen
    // The bridge restarts (a new process): whatever was sent before it started is
    // refused, even what it never saw.
    std::vector<uint8_t> before_restart;
    plant.seal("SENSOR_MRU", &b, 1, before_restart);
    Authenticator restarted_bridge(key, Authenticator::now_ns());
    CHECK(open_copy(restarted_bridge, "SENSOR_MRU", before_restart) == AuthVerdict::Replayed);
    std::vector<uint8_t> after_restart;
    plant.seal("SENSOR_MRU", &b, 1, after_restart);
    CHECK(open_copy(restarted_bridge, "SENSOR_MRU", after_restart) == AuthVerdict::Accepted);
    // A restarted sender has a new boot id: its numbering starts again, and is accepted.
    Authenticator restarted_plant(key);
    std::vector<uint8_t> fresh;
    restarted_plant.seal("SENSOR_MRU", &b, 1, fresh);
    CHECK(open_copy(bridge, "SENSOR_MRU", fresh) == AuthVerdict::Accepted);
}

TEST_CASE("run key: key files are 0600, exactly 32 bytes, never overwritten") {
    namespace fs = std::filesystem;
    const fs::path dir = fs::path(DETUNE_TEST_OUT) / "keys";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string path = (dir / "run.key").string();
    const RunKey key = generate_run_key();
    write_key_file(path, key);
    struct stat st {};
    REQUIRE(::stat(path.c_str(), &st) == 0);
    CHECK((st.st_mode & 0777) == 0600);
    CHECK(read_key_file(path) == key);
    CHECK_THROWS_WITH(write_key_file(path, key), Catch::Contains(path + ": cannot create the key file: File exists"));
    ::chmod(path.c_str(), 0644);
    CHECK_THROWS_WITH(read_key_file(path), Catch::Contains("has mode 0644: others may read it; make it 0600"));
    ::chmod(path.c_str(), 0600);
    ::truncate(path.c_str(), 31);
    CHECK_THROWS_WITH(read_key_file(path), Catch::Contains("a run key is exactly 32 bytes"));
    // The pipe a child inherits carries the key and nothing else.
    const int fd = key_pipe_for_child(key);
    CHECK(fd >= 10);
    CHECK(read_key_fd(fd) == key);
}
