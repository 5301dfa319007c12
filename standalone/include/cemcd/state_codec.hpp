// The one codec of the world's state: WorldState, and the protocol's state
// a front end keeps beside it (StageProgress, ProtocolState, StageSpec,
// ProtocolLaws), field by field (field_codec.hpp), in a versioned format.
// The standalone checkpoint (cli/checkpoint.cpp) and the YADE plugin's saved
// state (yade_plugin/src/bridge.cpp) both write and read it; their headers,
// CRCs and files are theirs. Bytes in, bytes out: no I/O.
//
// Versions (the checkpoint's format versions; older ones read as the
// default of what they lack): 4: the 64-byte Contact; 5: solver.extrapolate;
// 6: solver.threads; 7: BondKinetics::rupture; 8: solver.warm_start; 9:
// solver.method and the other methods' settings; 10: WorldState::last_breaks;
// 11: solver.admm_penalty and solver.admm_relaxation.
#pragma once

#include <cstdint>
#include <string>

#include "cemcd/field_codec.hpp"
#include "cemcd/protocol.hpp"
#include "cemcd/state.hpp"

namespace cemcd {

inline constexpr std::uint32_t kStateVersion = 11;
// The oldest version that holds a step's bond ruptures (and the run book's).
inline constexpr std::uint32_t kStateVersionWithBreaks = 10;
inline constexpr std::uint32_t kOldestStateVersion = 4;
// A state with solver.warm_start = 1 is written as version 7: the bytes
// cemcd wrote before version 8, so that a sample remade now has the hash a
// `sample.from` case and its checkpoints recorded (--resume checks it).
inline constexpr std::uint32_t kStateVersionWithoutWarmStart = 7;

// The oldest version that holds these settings (a setting newer than
// version 7 at its default needs no newer version) and this state (no bond
// ruptures of the last step: version 9 or older; with them, 10 or newer).
std::uint32_t oldest_state_version(const Settings& settings);
std::uint32_t oldest_state_version(const WorldState& state);

// The field lists, for a front end that writes these structs inside its own
// (FieldWriter / FieldReader; defined in state_codec.cpp for both).
template <class A> void fields(A& a, WorldState& s);
template <class A> void fields(A& a, StageProgress& p);
template <class A> void fields(A& a, ProtocolState& p);
template <class A> void fields(A& a, StageSpec& s);
template <class A> void fields(A& a, ProtocolLaws& l);

// The state alone, in `version` (kOldestStateVersion to kStateVersion).
// decode throws std::runtime_error on bytes that end early or hold more;
// whether the state is consistent is check_world_state's (world.hpp).
std::string encode_world_state(const WorldState& state, std::uint32_t version);
WorldState decode_world_state(const std::string& bytes, std::uint32_t version);

}  // namespace cemcd
