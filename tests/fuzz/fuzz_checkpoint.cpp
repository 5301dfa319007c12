// libFuzzer target: the checkpoint reader, then the World a checkpoint
// restores (docs/reliability.md). The first byte of the input picks the
// form: even, the rest is the file as it is (a random change must fail
// the CRC); odd, the rest is sealed with its right CRC-64 first, so that
// the decoder and the state checks behind the CRC are fuzzed too (a writer
// with a bug). Damage must end in CheckpointError or InputError; a decoded
// file must encode back to the same bytes; anything else is a finding.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "cemcd/crc64.hpp"
#include "cemcd/world.hpp"
#include "checkpoint.hpp"
#include "fuzz_limits.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] & 1) {
    const std::uint64_t crc = cemcd::crc64(bytes.data(), bytes.size());
    bytes.append(reinterpret_cast<const char*>(&crc), sizeof crc);
  }
  using namespace cemcd;
  try {
    cli::Checkpoint c = cli::decode_checkpoint(bytes);
    std::uint32_t version = 0;
    std::memcpy(&version, bytes.data() + 8, 4);
    if (c.verified && version == oldest_state_version(c.world) &&
        cli::encode_checkpoint(c.case_hash, c.world, c.book) != bytes)
      std::abort();  // read and written differently: a field is lost or changed
    World world(std::move(c.world));
    (void)world.disks();
    (void)world.contacts();
    (void)world.kinetic_energy();
    if (world.n_disks() <= 64 && world.state().contacts.size() <= 512) {
      world.set_solver(fuzz::capped(world.state().solver));
      world.step();
    }
  } catch (const cli::CheckpointError&) {
  } catch (const InputError&) {
  }
  return 0;
}
