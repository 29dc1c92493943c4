// The messages of the remote-policy protocol (docs/remote_policy.md) in msgpack: requests the
// evaluator sends (reset_episode, reset_skill, act with the observation), and the server's
// metadata, acknowledgements and keyframe actions. Arrays travel as openpi-style ndarray maps
// {"__ndarray__": true, "data": bin, "dtype": "<f4", "shape": [...]} whose keys are msgpack bin.
// Decoders are strict: every violation is reported as a message naming the key and what was
// expected (the remote policy maps it to PolicyStatus::kMalformed).
#pragma once

#include <decobench/policy/observation.h>
#include <decobench/policy/policy.h>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace decobench::policy::remote {

// The protocol version this client speaks (metadata key "protocol_version").
inline constexpr int kProtocolVersion = 1;
// The value of the metadata key "protocol".
inline constexpr const char* kProtocolName = "decobench-remote";

// What the server says about itself when a client connects.
struct Metadata {
  int protocol_version = kProtocolVersion;
  std::string policy;  // the server's policy name ("policy" key; "" when absent)
  // The observation keys the server wants (all when absent), e.g. {"front_rgb", "tcp_pose"}.
  std::optional<std::vector<std::string>> observation_keys;
  std::vector<std::string> keys;  // every key of the metadata map, in order
};

// A client request as the server sees it.
struct Request {
  std::string type;         // "reset_episode", "reset_skill" or "act"
  std::string instruction;  // reset_skill, act
  Observation observation;  // act (cameras only with the keys that were sent)
};

// Every observation key `observation` provides, in the order EncodeAct writes them: "cameras",
// then per camera <name>_rgb, _depth, _mask, _point_cloud, _intrinsics, _extrinsics, _near,
// _far, then tcp_pose, gripper_open, gripper_open_amount, joint_positions, joint_velocities,
// time. A camera contributes only the images it has.
std::vector<std::string> ObservationKeys(const Observation& observation);

// {"type": "reset_episode"}.
std::string EncodeResetEpisode();
// {"type": "reset_skill", "instruction": ...}.
std::string EncodeResetSkill(const std::string& instruction);
// {"type": "act", "instruction": ..., "observation": {...}} with the keys in `keys` only (all
// when null). Returns "" and fills `out`, or names a wanted key the observation lacks.
std::string EncodeAct(const std::string& instruction, const Observation& observation,
                      const std::vector<std::string>* keys, std::string& out);

// Decodes the connect-time metadata map ("" on success, else what is wrong).
std::string DecodeMetadata(std::string_view bytes, Metadata& out);
// Checks an acknowledgement of a reset: exactly {"ok": true}.
std::string DecodeResetReply(std::string_view bytes);
// Decodes an act reply into `out`: tcp_pose [7] (x y z qx qy qz qw, unit quaternion),
// gripper_open bool, optional ignore_collisions bool, motion "auto"|"linear"|"planned" and
// goal_pose [7] (or nil); "server_timing" and "info" are allowed and ignored, any other key is
// an error. A pose is an ndarray of float32/float64 or an array of 7 numbers.
std::string DecodeActionReply(std::string_view bytes, PolicyAction& out);

// The server's side, for servers written in C++ and for tests.
std::string EncodeMetadata(const Metadata& metadata);
// {"ok": true}.
std::string EncodeResetReply();
// The act reply for `action` (poses as float64 ndarrays; goal_pose only when set).
std::string EncodeActionReply(const PolicyAction& action);
// Decodes a request; an act's observation is rebuilt from whatever keys it carries (point
// clouds are checked for shape and dropped: they follow from depth and calibration).
std::string DecodeRequest(std::string_view bytes, Request& out);

// "auto", "linear", "planned".
const char* MotionModeName(motion::MotionMode mode);

}  // namespace decobench::policy::remote
