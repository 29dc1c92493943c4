// The remote-policy protocol without a server: msgpack round trips of every message, strict
// rejection of malformed replies, the remote: spec parser and the nearest-demo mask features.
#include <arpa/inet.h>
#include <decobench/config.h>
#include <decobench/eval/evaluator.h>
#include <decobench/policy/nearest_demo_policy.h>
#include <decobench/policy/remote_codec.h>
#include <decobench/policy/remote_policy.h>
#include <decobench/policy/remote_websocket.h>
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <msgpack.hpp>

namespace decobench::policy {
namespace {

using remote::DecodeActionReply;
using testing::HasSubstr;

// A small observation with two cameras: 3 x 4 images with distinct values per pixel.
Observation SampleObservation() {
  Observation obs;
  for (const char* name : {"front", "wrist"}) {
    render::CameraFrame f;
    f.name = name;
    f.width = 4;
    f.height = 3;
    f.near = 0.01;
    f.far = 3.5;
    for (int i = 0; i < 12; ++i) {
      for (int c = 0; c < 3; ++c) f.rgb.push_back(static_cast<uint8_t>(10 * i + c));
      f.depth.push_back(i == 5 ? 3.5f : 0.5f + 0.01f * i);  // pixel 5 sees nothing
      f.segmentation.push_back(i % 3 - 1);
    }
    f.intrinsics << 2.0, 0.0, 1.5, 0.0, 2.0, 1.0, 0.0, 0.0, 1.0;
    f.extrinsics.setIdentity();
    f.extrinsics.block<3, 1>(0, 3) = Eigen::Vector3d(0.1, -0.2, 1.3);
    f.extrinsics.block<3, 3>(0, 0) =
        Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    obs.cameras.push_back(f);
  }
  obs.tcp_pose = {{0.3, -0.1, 1.0}, Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0)};
  obs.gripper_open = false;
  obs.gripper_open_amount = 0.012;
  for (int j = 0; j < 7; ++j) {
    obs.joint_positions[j] = 0.1 * j - 0.3;
    obs.joint_velocities[j] = -0.01 * j;
  }
  obs.time = 4.25;
  return obs;
}

// msgpack of a map built by `fill` (a reply as a hand-written server would send it).
template <typename F>
std::string Pack(F fill) {
  msgpack::sbuffer buffer;
  msgpack::packer<msgpack::sbuffer> pk(buffer);
  fill(pk);
  return std::string(buffer.data(), buffer.size());
}

void PackKey(msgpack::packer<msgpack::sbuffer>& pk, const std::string& key, bool bin = false) {
  if (bin) {
    pk.pack_bin(key.size());
    pk.pack_bin_body(key.data(), key.size());
  } else {
    pk.pack(key);
  }
}

void PackArray(msgpack::packer<msgpack::sbuffer>& pk, const std::vector<double>& v,
               const std::string& dtype = "<f8", bool bin_keys = true) {
  pk.pack_map(4);
  PackKey(pk, "__ndarray__", bin_keys);
  pk.pack_true();
  PackKey(pk, "data", bin_keys);
  std::string data;
  if (dtype == "<f4") {
    for (double x : v) {
      const float f = static_cast<float>(x);
      data.append(reinterpret_cast<const char*>(&f), 4);
    }
  } else if (dtype == "<i4") {
    for (double x : v) {
      const int32_t i = static_cast<int32_t>(x);
      data.append(reinterpret_cast<const char*>(&i), 4);
    }
  } else {
    data.append(reinterpret_cast<const char*>(v.data()), 8 * v.size());
  }
  pk.pack_bin(data.size());
  pk.pack_bin_body(data.data(), data.size());
  PackKey(pk, "dtype", bin_keys);
  pk.pack(dtype);
  PackKey(pk, "shape", bin_keys);
  pk.pack_array(1);
  pk.pack(v.size());
}

const std::vector<double> kPose = {0.4, 0.1, 0.9, 1.0, 0.0, 0.0, 0.0};

TEST(RemoteCodecTest, ObservationRoundTrip) {
  const Observation obs = SampleObservation();
  std::string bytes;
  ASSERT_EQ(remote::EncodeAct("open the top drawer", obs, nullptr, bytes), "");
  remote::Request request;
  ASSERT_EQ(remote::DecodeRequest(bytes, request), "");
  EXPECT_EQ(request.type, "act");
  EXPECT_EQ(request.instruction, "open the top drawer");
  const Observation& back = request.observation;
  ASSERT_EQ(back.cameras.size(), 2u);
  for (size_t c = 0; c < 2; ++c) {
    const render::CameraFrame &a = obs.cameras[c], &b = back.cameras[c];
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.width, 4);
    EXPECT_EQ(b.height, 3);
    EXPECT_EQ(b.rgb, a.rgb);
    EXPECT_EQ(b.depth, a.depth);
    EXPECT_EQ(b.segmentation, a.segmentation);
    EXPECT_EQ(b.intrinsics, a.intrinsics);
    EXPECT_EQ(b.extrinsics, a.extrinsics) << "row-major on the wire, Eigen in memory";
    EXPECT_EQ(b.near, a.near);
    EXPECT_EQ(b.far, a.far);
  }
  EXPECT_EQ(back.tcp_pose.position, obs.tcp_pose.position);
  EXPECT_TRUE(back.tcp_pose.orientation.isApprox(obs.tcp_pose.orientation, 0.0));
  EXPECT_EQ(back.gripper_open, obs.gripper_open);
  EXPECT_EQ(back.gripper_open_amount, obs.gripper_open_amount);
  EXPECT_EQ(back.joint_positions, obs.joint_positions);
  EXPECT_EQ(back.joint_velocities, obs.joint_velocities);
  EXPECT_EQ(back.time, obs.time);
}

TEST(RemoteCodecTest, ObservationKeysOrderAndPointCloud) {
  const Observation obs = SampleObservation();
  const std::vector<std::string> keys = remote::ObservationKeys(obs);
  ASSERT_GE(keys.size(), 3u);
  EXPECT_EQ(keys.front(), "cameras");
  EXPECT_THAT(
      keys, testing::IsSupersetOf({"front_rgb", "front_depth", "front_mask", "front_point_cloud",
                                   "front_intrinsics", "front_extrinsics", "wrist_far", "tcp_pose",
                                   "gripper_open", "gripper_open_amount", "joint_positions",
                                   "joint_velocities", "time"}));
  // Only the wanted keys are sent; the point cloud is the world frame, NaN where nothing is seen.
  const std::vector<std::string> wanted = {"front_point_cloud", "time"};
  std::string bytes;
  ASSERT_EQ(remote::EncodeAct("x", obs, &wanted, bytes), "");
  const msgpack::object_handle h = msgpack::unpack(bytes.data(), bytes.size());
  const msgpack::object& root = h.get();
  const msgpack::object* observation = nullptr;
  for (uint32_t i = 0; i < root.via.map.size; ++i) {
    if (root.via.map.ptr[i].key.as<std::string>() == "observation") {
      observation = &root.via.map.ptr[i].val;
    }
  }
  ASSERT_NE(observation, nullptr);
  ASSERT_EQ(observation->via.map.size, 2u);
  EXPECT_EQ(observation->via.map.ptr[0].key.as<std::string>(), "front_point_cloud");
  const msgpack::object& cloud = observation->via.map.ptr[0].val;
  std::string data, dtype;
  std::vector<uint64_t> shape;
  for (uint32_t i = 0; i < cloud.via.map.size; ++i) {
    const msgpack::object& k = cloud.via.map.ptr[i].key;
    ASSERT_EQ(k.type, msgpack::type::BIN) << "ndarray keys are bin, as openpi writes them";
    const std::string key(k.via.bin.ptr, k.via.bin.size);
    if (key == "data")
      data.assign(cloud.via.map.ptr[i].val.via.bin.ptr, cloud.via.map.ptr[i].val.via.bin.size);
    if (key == "dtype") dtype = cloud.via.map.ptr[i].val.as<std::string>();
    if (key == "shape") shape = cloud.via.map.ptr[i].val.as<std::vector<uint64_t>>();
  }
  EXPECT_EQ(dtype, "<f4");
  EXPECT_EQ(shape, (std::vector<uint64_t>{3, 4, 3}));
  ASSERT_EQ(data.size(), 3u * 4u * 3u * 4u);
  const float* p = reinterpret_cast<const float*>(data.data());
  const render::CameraFrame& front = obs.cameras[0];
  for (int i = 0; i < 12; ++i) {
    if (i == 5) {
      EXPECT_TRUE(std::isnan(p[3 * i])) << "no surface at pixel 5";
      continue;
    }
    const Eigen::Vector3d w = render::PixelToWorld(front, i / 4, i % 4, front.depth[i]);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[3 * i + k], w[k], 1e-6);
  }
  const std::vector<std::string> absent = {"left_shoulder_rgb"};
  EXPECT_THAT(remote::EncodeAct("x", obs, &absent, bytes), HasSubstr("left_shoulder_rgb"));
}

TEST(RemoteCodecTest, ResetMessagesAndAcknowledgement) {
  remote::Request r;
  ASSERT_EQ(remote::DecodeRequest(remote::EncodeResetEpisode(), r), "");
  EXPECT_EQ(r.type, "reset_episode");
  ASSERT_EQ(remote::DecodeRequest(remote::EncodeResetSkill("close the drawer"), r), "");
  EXPECT_EQ(r.type, "reset_skill");
  EXPECT_EQ(r.instruction, "close the drawer");
  EXPECT_EQ(remote::DecodeResetReply(remote::EncodeResetReply()), "");
  EXPECT_NE(remote::DecodeResetReply(Pack([](auto& pk) {
              pk.pack_map(1);
              pk.pack(std::string("ok"));
              pk.pack_false();
            })),
            "");
}

TEST(RemoteCodecTest, ActionReplyRoundTrip) {
  PolicyAction action;
  action.tcp_pose = Pose::FromXyzXyzw({0.5, 0.05, 0.95, 0.0, 1.0, 0.0, 0.0});
  action.gripper_open = false;
  action.ignore_collisions = true;
  action.mode = motion::MotionMode::kLinear;
  action.goal_pose = Pose::FromXyzXyzw({0.45, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0});
  PolicyAction back;
  ASSERT_EQ(DecodeActionReply(remote::EncodeActionReply(action), back), "");
  EXPECT_EQ(back.tcp_pose.ToXyzXyzw(), action.tcp_pose.ToXyzXyzw());
  EXPECT_FALSE(back.gripper_open);
  EXPECT_TRUE(back.ignore_collisions);
  EXPECT_EQ(back.mode, motion::MotionMode::kLinear);
  ASSERT_TRUE(back.goal_pose.has_value());
  EXPECT_EQ(back.goal_pose->ToXyzXyzw(), action.goal_pose->ToXyzXyzw());

  action.goal_pose.reset();
  ASSERT_EQ(DecodeActionReply(remote::EncodeActionReply(action), back), "");
  EXPECT_FALSE(back.goal_pose.has_value());
}

TEST(RemoteCodecTest, ActionReplyAcceptsListsFloat32AndStrKeyedArrays) {
  PolicyAction a;
  // A plain array of numbers (ints allowed), no optional keys.
  ASSERT_EQ(DecodeActionReply(Pack([](auto& pk) {
                                pk.pack_map(2);
                                pk.pack(std::string("tcp_pose"));
                                pk.pack(std::vector<double>{0.4, 0.1, 1, 0, 0, 0, 1});
                                pk.pack(std::string("gripper_open"));
                                pk.pack_true();
                              }),
                              a),
            "");
  EXPECT_TRUE(a.gripper_open);
  EXPECT_FALSE(a.ignore_collisions);
  EXPECT_EQ(a.mode, motion::MotionMode::kAuto);
  EXPECT_DOUBLE_EQ(a.tcp_pose.position.z(), 1.0);
  // float32 ndarray with str keys; nil goal; ignored extras.
  ASSERT_EQ(DecodeActionReply(Pack([](auto& pk) {
                                pk.pack_map(5);
                                pk.pack(std::string("tcp_pose"));
                                PackArray(pk, kPose, "<f4", false);
                                pk.pack(std::string("gripper_open"));
                                pk.pack_false();
                                pk.pack(std::string("goal_pose"));
                                pk.pack_nil();
                                pk.pack(std::string("server_timing"));
                                pk.pack_map(0);
                                pk.pack(std::string("info"));
                                pk.pack(std::string("anything"));
                              }),
                              a),
            "");
  EXPECT_NEAR(a.tcp_pose.position.x(), 0.4, 1e-7);
  EXPECT_FALSE(a.goal_pose.has_value());
}

TEST(RemoteCodecTest, MalformedRepliesAreNamed) {
  struct Case {
    std::string name;
    std::string bytes;
    std::string expect;
  };
  auto reply = [](auto pose_fill, bool with_gripper = true) {
    return Pack([&](auto& pk) {
      pk.pack_map(with_gripper ? 2 : 1);
      pk.pack(std::string("tcp_pose"));
      pose_fill(pk);
      if (with_gripper) {
        pk.pack(std::string("gripper_open"));
        pk.pack_true();
      }
    });
  };
  const std::vector<Case> cases = {
      {"six-element ndarray", reply([](auto& pk) {
         PackArray(pk, {0.4, 0.1, 0.9, 1, 0, 0});
       }),
       "reply.tcp_pose: shape [6], expected [7] (x y z qx qy qz qw)"},
      {"six-element list", reply([](auto& pk) {
         pk.pack(std::vector<double>{0, 0, 0, 0, 0, 1});
       }),
       "reply.tcp_pose: 6 numbers, expected 7"},
      {"int dtype", reply([](auto& pk) { PackArray(pk, kPose, "<i4"); }),
       "reply.tcp_pose: dtype <i4, expected <f8 or <f4"},
      {"zero quaternion", reply([](auto& pk) {
         PackArray(pk, {0.4, 0.1, 0.9, 0, 0, 0, 0});
       }),
       "reply.tcp_pose:"},
      {"nan", reply([](auto& pk) {
         PackArray(pk, {0.4, NAN, 0.9, 1, 0, 0, 0});
       }),
       "reply.tcp_pose[1]: not finite"},
      {"pose as str", reply([](auto& pk) { pk.pack(std::string("0.4 0.1")); }),
       "reply.tcp_pose: a str"},
      {"no gripper", reply([](auto& pk) { PackArray(pk, kPose); }, false),
       "missing key 'gripper_open'"},
      {"gripper as int", Pack([](auto& pk) {
         pk.pack_map(2);
         pk.pack(std::string("tcp_pose"));
         PackArray(pk, kPose);
         pk.pack(std::string("gripper_open"));
         pk.pack(1);
       }),
       "reply.gripper_open: a int, expected a bool"},
      {"unknown key", Pack([](auto& pk) {
         pk.pack_map(3);
         pk.pack(std::string("tcp_pose"));
         PackArray(pk, kPose);
         pk.pack(std::string("gripper_open"));
         pk.pack_true();
         pk.pack(std::string("goal"));
         pk.pack_nil();
       }),
       "reply: unknown key 'goal'"},
      {"bad motion", Pack([](auto& pk) {
         pk.pack_map(3);
         pk.pack(std::string("tcp_pose"));
         PackArray(pk, kPose);
         pk.pack(std::string("gripper_open"));
         pk.pack_true();
         pk.pack(std::string("motion"));
         pk.pack(std::string("teleport"));
       }),
       "reply.motion"},
      {"not a map", Pack([](auto& pk) {
         pk.pack(std::vector<int>{1, 2});
       }),
       "reply: a array, expected a map"},
      {"not msgpack", std::string("\xc1 nonsense"), "reply: not msgpack"},
      {"empty", std::string(), "reply: an empty message"},
      {"trailing bytes", remote::EncodeResetReply() + "x", "trailing bytes"},
      {"short data", Pack([](auto& pk) {
         pk.pack_map(2);
         pk.pack(std::string("tcp_pose"));
         pk.pack_map(4);
         PackKey(pk, "__ndarray__", true);
         pk.pack_true();
         PackKey(pk, "data", true);
         pk.pack_bin(8);
         pk.pack_bin_body("12345678", 8);
         PackKey(pk, "dtype", true);
         pk.pack(std::string("<f8"));
         PackKey(pk, "shape", true);
         pk.pack(std::vector<int>{7});
         pk.pack(std::string("gripper_open"));
         pk.pack_true();
       }),
       "8 data bytes, but shape [7] of dtype <f8 needs 56"},
  };
  for (const Case& c : cases) {
    PolicyAction a;
    EXPECT_THAT(DecodeActionReply(c.bytes, a), HasSubstr(c.expect)) << c.name;
  }
}

TEST(RemoteCodecTest, MetadataIsChecked) {
  remote::Metadata m;
  m.policy = "mine";
  m.observation_keys = std::vector<std::string>{"front_rgb", "tcp_pose"};
  remote::Metadata back;
  ASSERT_EQ(remote::DecodeMetadata(remote::EncodeMetadata(m), back), "");
  EXPECT_EQ(back.policy, "mine");
  EXPECT_EQ(back.observation_keys, m.observation_keys);
  EXPECT_THAT(back.keys,
              testing::ElementsAre("protocol", "protocol_version", "policy", "observation_keys"));

  auto meta = [](int version) {
    return Pack([&](auto& pk) {
      pk.pack_map(1);
      pk.pack(std::string("protocol_version"));
      pk.pack(version);
    });
  };
  EXPECT_EQ(remote::DecodeMetadata(meta(1), back), "");
  EXPECT_FALSE(back.observation_keys.has_value());
  EXPECT_THAT(remote::DecodeMetadata(meta(2), back), HasSubstr("version 2, this client 1"));
  EXPECT_THAT(remote::DecodeMetadata(Pack([](auto& pk) {
                                       pk.pack_map(1);
                                       pk.pack(std::string("name"));
                                       pk.pack(std::string("pi0"));
                                     }),
                                     back),
              HasSubstr("no \"protocol_version\" (keys: name)"));
}

TEST(RemoteSpecTest, ParsesUrlAndQuery) {
  RemotePolicyConfig c = ParseRemoteSpec("remote:ws://127.0.0.1:8000");
  EXPECT_EQ(c.host, "127.0.0.1");
  EXPECT_EQ(c.port, 8000);
  EXPECT_EQ(c.path, "/");
  EXPECT_EQ(c.timeout, 60.0);
  EXPECT_EQ(c.connect_timeout, 10.0);
  EXPECT_EQ(c.retries, 2);
  EXPECT_EQ(c.Url(), "ws://127.0.0.1:8000/");
  EXPECT_EQ(c.spec, "remote:ws://127.0.0.1:8000");

  c = ParseRemoteSpec(
      "remote:ws://gpu-box/policy?timeout=2.5&connect_timeout=1&retries=0&retry_delay=0.1&"
      "max_message_mb=8");
  EXPECT_EQ(c.host, "gpu-box");
  EXPECT_EQ(c.port, 8000) << "the openpi default port";
  EXPECT_EQ(c.path, "/policy");
  EXPECT_EQ(c.timeout, 2.5);
  EXPECT_EQ(c.connect_timeout, 1.0);
  EXPECT_EQ(c.retries, 0);
  EXPECT_EQ(c.retry_delay, 0.1);
  EXPECT_EQ(c.max_message_mb, 8.0);
  EXPECT_EQ(ParseRemoteSpec("remote:ws://[::1]:9000").host, "::1");
  EXPECT_EQ(ParseRemoteSpec("remote:ws://[::1]:9000").Url(), "ws://[::1]:9000/");

  for (const char* bad : {"remote:http://h:1", "remote:wss://h:1", "remote:ws://:8000",
                          "remote:ws://h:0", "remote:ws://h:99999", "remote:ws://h:80x",
                          "remote:ws://h:", "remote:ws://h?timeout=-1", "remote:ws://h?timeout",
                          "remote:ws://h?retries=1.5", "remote:ws://h?colour=red", "oracle"}) {
    EXPECT_THROW(ParseRemoteSpec(bad), std::invalid_argument) << bad;
  }
  try {
    ParseRemoteSpec("remote:ws://h?colour=red");
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown query key 'colour'"));
    EXPECT_THAT(e.what(), HasSubstr("docs/remote_policy.md"));
  }
}

TEST(RemoteSpecTest, EvaluatorKnowsRemotePolicies) {
  const task::TaskRegistry registry = task::TaskRegistry::Load(kTaskDir);
  const task::InstructionLibrary library = task::LibraryFromRegistry(registry);
  EXPECT_NO_THROW(
      eval::MakePolicyFactory("remote:ws://127.0.0.1:8000?timeout=5", registry, library));
  EXPECT_THROW(eval::MakePolicyFactory("remote:ws://127.0.0.1:8000?bogus=1", registry, library),
               std::invalid_argument);
  try {
    eval::MakePolicyFactory("nope", registry, library);
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("remote:ws://"));
  }
}

TEST(RemotePolicyTest, NoServerIsDisconnectedNotAnException) {
  // A port that is bound but not listening refuses connections at once.
  int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
  socklen_t len = sizeof(addr);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  const int port = ntohs(addr.sin_port);
  RemotePolicy policy(ParseRemoteSpec(
      fmt::format("remote:ws://127.0.0.1:{}?retries=2&retry_delay=0.01&connect_timeout=2", port)));
  policy.ResetEpisode();
  policy.ResetSkill("open the top drawer");
  const PolicyReply reply = policy.Act(SampleObservation());
  ::close(fd);
  EXPECT_EQ(reply.status, PolicyStatus::kDisconnected);
  EXPECT_THAT(reply.detail, HasSubstr("cannot connect (3 attempts"));
  EXPECT_THAT(reply.detail, HasSubstr("Connection refused"));
  EXPECT_EQ(policy.stats().connection_attempts, 3);
  EXPECT_EQ(policy.Name(), policy.config().spec);
}

TEST(RemotePolicyTest, SilentServerTimesOutWithinTheBound) {
  // Listening but never answering: the kernel accepts the TCP connection, the handshake stalls.
  int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
  ASSERT_EQ(::listen(fd, 4), 0);
  socklen_t len = sizeof(addr);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  RemotePolicy policy(ParseRemoteSpec(
      fmt::format("remote:ws://127.0.0.1:{}?retries=1&retry_delay=0&connect_timeout=0.2",
                  ntohs(addr.sin_port))));
  policy.ResetEpisode();
  const PolicyReply reply = policy.Act(SampleObservation());
  ::close(fd);
  EXPECT_EQ(reply.status, PolicyStatus::kTimeout);
  EXPECT_THAT(reply.detail, HasSubstr("cannot connect (2 attempts, connect_timeout=0.2 s)"));
  // The failure sticks for the episode; the next episode tries again.
  EXPECT_EQ(policy.Act(SampleObservation()).status, PolicyStatus::kTimeout);
  policy.ResetEpisode();
  EXPECT_EQ(policy.stats().connection_attempts, 4);
}

TEST(NearestDemoTest, MaskBoxesAndDistance) {
  // 3 x 4 mask: geom 2 in the top-left 2 x 2, geom 7 at (2, 3), background elsewhere.
  const std::vector<int32_t> m = {2, 2, -1, -1, 2, 2, -1, -1, -1, -1, -1, 7};
  const CameraMasks a = MaskBoxes("front", 4, 3, m);
  ASSERT_EQ(a.boxes.size(), 2u);
  EXPECT_EQ(a.boxes[0], (MaskBox{2, 0, 1, 0, 1}));
  EXPECT_EQ(a.boxes[1], (MaskBox{7, 2, 2, 3, 3}));
  std::vector<int32_t> moved = m;
  moved[2] = 2;  // geom 2 now reaches column 2
  moved[11] = -1;
  const CameraMasks b = MaskBoxes("front", 4, 3, moved);
  EXPECT_EQ(MaskDistance({a}, {a}), 0);
  EXPECT_EQ(MaskDistance({a}, {b}), 1 + (4 + 3)) << "one edge moved by 1, geom 7 vanished";
  EXPECT_EQ(MaskDistance({a}, {MaskBoxes("wrist", 4, 3, m)}), -1) << "no shared camera";
  EXPECT_EQ(MaskDistance({a}, {MaskBoxes("front", 3, 4, m)}), -1) << "sizes must match";
}

}  // namespace
}  // namespace decobench::policy
