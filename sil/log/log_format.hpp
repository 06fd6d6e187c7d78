// LCM's event-log format, as Detune writes and reads it (the same bytes
// lcm::LogFile writes; lcm/eventlog.c): each event is
//
//   uint32 sync word 0xEDA1DA01 | int64 event number | int64 timestamp |
//   int32 channel length | int32 data length | channel bytes | data bytes
//
// all big-endian, event numbers 0, 1, 2, ... with no gap. On top of it a
// Detune log carries integrity records (detune.log_integrity_t on channel
// LOG_INTEGRITY): a checkpoint after every kCheckpointInterval messages and a
// final one, each with the count of events and the BLAKE2b-256 hash of every
// byte before it.
#pragma once

#include <cstddef>
#include <cstdint>

namespace detune::sil::log_format {

inline constexpr uint32_t kSyncWord = 0xEDA1DA01u;
// sync word + event number + timestamp + channel length + data length
inline constexpr size_t kHeaderSize = 4 + 8 + 8 + 4 + 4;
// LCM's own limit on a channel name (LCM_MAX_CHANNEL_NAME_LENGTH).
inline constexpr int32_t kMaxChannelLength = 63;
// The largest message of sil/lcmtypes is run_config_t, ~16.4 KB; 1 MiB bounds
// a frame so that a damaged length is refused rather than believed.
inline constexpr int32_t kMaxDataLength = 1 << 20;

inline constexpr const char* kIntegrityChannel = "LOG_INTEGRITY";
inline constexpr size_t kHashSize = 32;
// Messages between checkpoints: a damaged byte is located within 1000
// messages (8.8 s of a lockstep ch6-s3 run, 113 messages per simulated second)
// for a 114-byte record each time (~150 KB of messages: 0.08 % of the log).
inline constexpr int64_t kCheckpointInterval = 1000;

}  // namespace detune::sil::log_format
