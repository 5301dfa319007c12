// checkpoint.bin: everything a run needs to continue bit for bit where it
// was (`cemcd run CASE --out DIR --resume`): the world's complete state
// (cemcd::WorldState, every vector and scalar) and the run's bookkeeping
// (RunBook), with a hash of the resolved case it belongs to.
//
// Format (version kCheckpointVersion below, little-endian, no padding bytes;
// versions 4-10 of the state codec, cemcd/state_codec.hpp; version 10 also
// adds the RunBook's ruptures by cause and shear start fabric):
//   "CEMCDCK2"  u32 version  u32 0x01020304 (byte order)  u64 case hash
//   u64 payload bytes, payload: WorldState (the core's codec) then RunBook,
//   field by field
//   (a vector: u64 count then its elements; a string: u64 length then bytes)
//   "CKPT.END"  u64 CRC-64/XZ of every byte before it (crc64.hpp)
// The CRC is checked before anything else is read: a damaged or truncated
// file is refused, never restored (docs/reliability.md). Files written before
// the CRC (magic "CEMCDCKP", no CRC after "CKPT.END") are still read, with
// Checkpoint::verified false; their structure and the restored state's
// consistency are checked, their numbers cannot be.
// Written to checkpoint.bin.tmp, flushed to the disk (fsync) and renamed: a
// kill, a crash or a full disk leaves the previous checkpoint or the new
// one, never half of one.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "cemcd/state.hpp"
#include "cemcd/state_codec.hpp"
#include "run_book.hpp"

namespace cemcd::cli {

// The checkpoint's format version is the state codec's (cemcd/state_codec.hpp:
// what each version adds), which also says what the RunBook holds.
inline constexpr std::uint32_t kCheckpointVersion = kStateVersion;
// Versions 4 (no solver.extrapolate; read as 0), 5 (no solver.threads;
// read as 1), 6 (no contact.rupture; read as displacement) and 7 (no
// solver.warm_start; read as 1) are still read.
inline constexpr std::uint32_t kOldestReadable = kOldestStateVersion;
// A state is written in the oldest version that holds it, the bytes of
// before (state_codec.hpp: kStateVersionWithoutWarmStart).
inline constexpr std::uint32_t kVersionWithoutWarmStart = kStateVersionWithoutWarmStart;
// Likewise a state whose method settings are all at their defaults is
// written as version 8 (or 7): only states that use them need version 9.
inline constexpr std::uint32_t kVersionWithoutMethod = 8;
// And a state without bond ruptures recorded (none in the last step, none
// counted in the book, no shear start fabric) as version 9 or older.
inline constexpr std::uint32_t kVersionWithoutBreaks = 9;
std::uint32_t oldest_version_for(const WorldState& world, const RunBook& book);

struct Checkpoint {
  std::uint64_t case_hash = 0;  // case_hash() of the resolved case
  WorldState world;
  RunBook book;
  bool verified = false;  // its CRC-64 matched (false: a file from before the CRC)
};

// A checkpoint that cannot be read (missing, truncated, another format).
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// 64-bit FNV-1a of the resolved case text (the case with its overrides).
std::uint64_t case_hash(const std::string& resolved_toml);

// What `[sample] from` records of the checkpoint it starts from: the FNV-1a
// 64 of the file as written before the CRC (magic "CEMCDCKP", no CRC), so
// that a sample remade now has the hash its dependent runs recorded.
std::uint64_t checkpoint_content_hash(const std::string& checkpoint_bytes);

std::string encode_checkpoint(std::uint64_t case_hash, const WorldState& world, const RunBook& book);
Checkpoint decode_checkpoint(const std::string& bytes);  // throws CheckpointError

// Atomic: PATH.tmp, then renamed. Throws std::runtime_error on I/O failure.
void write_checkpoint(const std::filesystem::path& path, std::uint64_t case_hash, const WorldState& world,
                      const RunBook& book);
Checkpoint read_checkpoint(const std::filesystem::path& path);  // throws CheckpointError

}  // namespace cemcd::cli
