#include "log/log_verifier.hpp"

#include "log/log_format.hpp"
#include "log/log_hash.hpp"
#include "log/log_reader.hpp"
#include "scenario/scenario.hpp"

#include <detune/log_integrity_t.hpp>
#include <detune/run_config_t.hpp>

#include <cstdio>
#include <cstring>
#include <memory>

namespace detune::sil {
namespace {

std::string seconds(int64_t utime) {
    char s[48];
    std::snprintf(s, sizeof s, "%.3f s", static_cast<double>(utime) * 1e-6);
    return s;
}

std::string hex64(uint64_t v) {
    char s[24];
    std::snprintf(s, sizeof s, "0x%016llx", static_cast<unsigned long long>(v));
    return s;
}

// One pass over the log; the first problem ends it.
class Verifier {
  public:
    Verifier(const uint8_t* data, size_t size) : reader_(data, size), data_(data) {}

    LogVerification run() {
        while (result_.problem.empty()) {
            const std::optional<LogFrame> frame = reader_.next();
            if (!frame) break;
            if (final_seen_) {
                fail(here(*frame), "an event after the final integrity record");
                break;
            }
            check(*frame);
            hash_.update(data_ + frame->offset, frame->end - frame->offset);
            if (frame->channel != log_format::kIntegrityChannel) {
                ++result_.messages;
                last_utime_ = frame->utime;
            }
            ++result_.events;
        }
        if (result_.problem.empty()) finish();
        result_.complete = result_.problem.empty();
        return result_;
    }

  private:
    LogPosition here(const LogFrame& f) const { return {f.number, f.offset, last_utime_}; }

    void fail(const LogPosition& where, const std::string& what) {
        if (!result_.problem.empty()) return;
        result_.break_at = where;
        result_.problem = "damaged at " + describe(where) + ": " + what;
    }

    void check(const LogFrame& f) {
        if (f.channel == log_format::kIntegrityChannel)
            check_integrity_record(f);
        else if (f.channel == "RUN_CONFIG")
            check_run_config(f);
    }

    void check_integrity_record(const LogFrame& f) {
        detune::log_integrity_t r{};
        if (r.decode(f.data, 0, f.size) != f.size) return fail(here(f), "the integrity record does not decode");
        const LogDigest digest = hash_.digest();
        std::string mismatch;
        if (r.events != result_.events)
            mismatch = "it counts " + std::to_string(r.events) + " events before it, the log has " +
                       std::to_string(result_.events);
        else if (r.messages != result_.messages)
            mismatch = "it counts " + std::to_string(r.messages) + " messages before it, the log has " +
                       std::to_string(result_.messages);
        else if (r.bytes != static_cast<int64_t>(f.offset))
            mismatch =
                "it counts " + std::to_string(r.bytes) + " bytes before it, the log has " + std::to_string(f.offset);
        else if (std::memcmp(r.hash, digest.data(), digest.size()) != 0)
            mismatch = "the hash of the bytes before it differs from the recorded one";
        if (!mismatch.empty()) return fail_since_sound(f, mismatch);
        ++result_.verified_records;
        result_.sound_end = {f.number + 1, f.end, last_utime_};
        result_.sound_messages = result_.messages;
        final_seen_ = r.final != 0;
    }

    // The damage lies after the last verified record and before this one.
    void fail_since_sound(const LogFrame& f, const std::string& why) {
        const LogPosition from = result_.sound_end;
        result_.break_at = from;
        result_.problem = "altered between " + describe(from) + " and " + describe(here(f)) +
                          ": the integrity record there does not match the log (" + why + ")";
    }

    void check_run_config(const LogFrame& f) {
        auto m = std::make_unique<detune::run_config_t>();  // 16 KiB: not on the stack
        if (m->decode(f.data, 0, f.size) != f.size) return fail(here(f), "RUN_CONFIG does not decode");
        if (m->text_length < 0 || m->text_length > static_cast<int32_t>(sizeof m->text))
            return fail(here(f), "RUN_CONFIG text_length " + std::to_string(m->text_length) + " outside [0, " +
                                     std::to_string(sizeof m->text) + "]");
        const std::string text(reinterpret_cast<const char*>(m->text), static_cast<size_t>(m->text_length));
        const uint64_t computed = fnv1a64(text);
        if (computed != static_cast<uint64_t>(m->scenario_hash))
            fail(here(f), "RUN_CONFIG's scenario_hash " + hex64(static_cast<uint64_t>(m->scenario_hash)) +
                              " is not the FNV-1a 64 of its text (" + hex64(computed) + ")");
    }

    void finish() {
        const LogPosition end{reader_.frames_read(), reader_.offset(), last_utime_};
        if (reader_.error()) return fail(end, "not a well-formed event: " + *reader_.error());
        if (!final_seen_) {
            result_.break_at = end;
            result_.problem = "truncated at " + describe(end) +
                              ": the log ends without its final integrity record (cut short, or its writer was "
                              "killed or never closed it)";
        }
    }

    LogReader reader_;
    const uint8_t* data_;
    LogHash hash_;
    LogVerification result_;
    int64_t last_utime_ = 0;
    bool final_seen_ = false;
};

}  // namespace

std::string describe(const LogPosition& p) {
    return "event #" + std::to_string(p.event) + ", byte offset " + std::to_string(p.offset) +
           ", t = " + seconds(p.utime);
}

LogVerification verify_log(const uint8_t* data, size_t size) {
    return Verifier(data, size).run();
}

}  // namespace detune::sil
