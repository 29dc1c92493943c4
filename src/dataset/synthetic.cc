#include <decobench/dataset/image_codec.h>
#include <decobench/dataset/synthetic.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace decobench::dataset {

namespace {

std::uint64_t SplitMix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Uniform in [0, 1) from a hash of the arguments.
double Unit(std::uint64_t a, std::uint64_t b, std::uint64_t c = 0) {
  return static_cast<double>(SplitMix(a * 1000003ULL ^ SplitMix(b * 7919ULL ^ SplitMix(c))) >> 11) *
         0x1.0p-53;
}

CameraFrame RenderCamera(const CameraSpec& cam, int c, int t, int index) {
  const int w = cam.width, h = cam.height;
  CameraFrame f;
  f.rgb.resize(static_cast<size_t>(w) * h * 3);
  f.depth.resize(static_cast<size_t>(w) * h);
  f.mask.resize(static_cast<size_t>(w) * h);
  struct Box {
    double x0, y0, x1, y1, depth;
    int id;
    std::uint8_t r, g, b;
  };
  std::vector<Box> boxes;
  for (int b = 0; b < 3; ++b) {
    double cx = 0.2 + 0.3 * b + 0.01 * t * (b + 1) + 0.02 * c + 0.01 * (index % 5);
    double cy = 0.55 + 0.1 * std::sin(0.2 * t + b);
    double half = 0.06 + 0.02 * b;
    boxes.push_back({cx - half, cy - half, cx + half, cy + half, 0.7 + 0.1 * b, 10 + b,
                     static_cast<std::uint8_t>(60 + 60 * b),
                     static_cast<std::uint8_t>(200 - 50 * b),
                     static_cast<std::uint8_t>(40 + 30 * b)});
  }
  const std::uint64_t seed = (static_cast<std::uint64_t>(index) << 40) ^
                             (static_cast<std::uint64_t>(t) << 20) ^ static_cast<std::uint64_t>(c);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t p = static_cast<size_t>(y) * w + x;
      const double u = (x + 0.5) / w, v = (y + 0.5) / h;
      double r = 90 + 80 * u, g = 100 + 60 * v, b = 120 + 20 * c;
      // Top rows: nothing within the far plane (depth = far); then a far wall and a floor.
      double depth = v < 0.15 ? cam.far : v < 0.4 ? 3.0 + u : 1.6 - 0.8 * (v - 0.4);
      int id = v < 0.4 ? -1 : 0;
      for (const Box& box : boxes) {
        if (u >= box.x0 && u < box.x1 && v >= box.y0 && v < box.y1) {
          r = box.r + 30 * (u - box.x0);
          g = box.g;
          b = box.b + 30 * (v - box.y0);
          depth = box.depth + 0.1 * (u - box.x0);
          id = box.id;
        }
      }
      const double noise = (Unit(seed, p) - 0.5) * 4.0;  // mild sensor-like noise
      f.rgb[3 * p + 0] = static_cast<std::uint8_t>(std::clamp(r + noise, 0.0, 255.0));
      f.rgb[3 * p + 1] = static_cast<std::uint8_t>(std::clamp(g + noise, 0.0, 255.0));
      f.rgb[3 * p + 2] = static_cast<std::uint8_t>(std::clamp(b + noise, 0.0, 255.0));
      // At the stored precision (millimetres), so that a round trip is exact.
      f.depth[p] = QuantizeDepth(static_cast<float>(depth), cam.far);
      f.mask[p] = id;
    }
  }
  Eigen::Affine3d pose = Eigen::Translation3d(0.5 + 0.1 * c, -0.3 + 0.01 * t, 1.2) *
                         Eigen::AngleAxisd(0.3 * c + 0.02 * t, Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(M_PI * 0.75, Eigen::Vector3d::UnitX());
  f.extrinsics = pose.matrix();
  return f;
}

}  // namespace

DatasetInfo SyntheticInfo(const std::string& task_id, int num_cameras, int width, int height,
                          bool images_at_keyframes_only) {
  static const char* kNames[] = {"front", "left_shoulder", "right_shoulder", "wrist"};
  DatasetInfo info;
  info.task_id = task_id;
  info.scene_xml = "<mujoco model=\"" + task_id + "\"><worldbody/></mujoco>";
  info.control_rate_hz = 20.0;
  info.images_at_keyframes_only = images_at_keyframes_only;
  info.created_by = "decobench synthetic " + task_id;
  for (int c = 0; c < num_cameras; ++c) {
    CameraSpec cam;
    cam.name = c < 4 ? kNames[c] : "cam" + std::to_string(c);
    cam.width = width;
    cam.height = height;
    const double f = 0.5 * height / std::tan(0.5 * 45.0 * M_PI / 180.0);
    cam.intrinsics << f, 0, 0.5 * width, 0, f, 0.5 * height, 0, 0, 1;
    cam.near = 0.01;
    cam.far = 10.0;
    info.cameras.push_back(cam);
  }
  return info;
}

Episode SyntheticEpisode(const DatasetInfo& info, int index, int num_frames, int num_keyframes,
                         int state_size) {
  Episode ep;
  ep.index = index;
  ep.task_id = info.task_id;
  ep.variation = index % 3;
  ep.variation_name = "variation " + std::to_string(ep.variation) + " (red → blue)";
  ep.seed = 0xDEC0BE4C00000000ULL + static_cast<std::uint64_t>(index);
  ep.instruction = "pick up the red block and put it in the bowl";
  ep.skill_chain = {"pick_block", "place_in_bowl"};
  ep.skill_instructions = {"pick up the red block", "put it in the bowl"};
  ep.success = index % 2 == 0;
  ep.extra_attributes = {{"generator", "synthetic"}, {"note", "ünïcödé ok"}};

  for (int k = 0; k < num_keyframes; ++k) {
    KeyframeAction kf;
    kf.frame_index =
        num_keyframes == 1
            ? num_frames - 1
            : static_cast<int>(std::lround((k + 1.0) * (num_frames - 1) / num_keyframes));
    kf.frame_index = std::max(kf.frame_index, k == 0 ? 0 : ep.keyframes.back().frame_index + 1);
    kf.tcp_pose = {0.3 + 0.05 * k, -0.1 * k, 0.9 - 0.02 * k, 1.0, 0.0, 0.0, 0.0};
    kf.gripper_open = k % 2;
    kf.ignore_collisions = k == num_keyframes - 1 ? 1 : 0;
    kf.skill_index = 2 * k < num_keyframes ? 0 : 1;
    ep.keyframes.push_back(kf);
  }
  std::vector<bool> has_images(num_frames, !info.images_at_keyframes_only);
  if (info.images_at_keyframes_only && num_frames > 0) {
    has_images[0] = true;
    for (const auto& kf : ep.keyframes) has_images[kf.frame_index] = true;
  }
  const int half = num_frames / 2;
  for (int t = 0; t < num_frames; ++t) {
    Frame f;
    f.time = t / info.control_rate_hz;
    const double s = 0.1 * t + index;
    const double qn = std::sqrt(1.0 + 0.01 * s * s);
    f.tcp_pose = {0.3 + 0.01 * t, 0.1 * std::sin(s), 0.8, 1.0 / qn, 0.1 * s / qn, 0.0, 0.0};
    f.gripper_open_amount = 0.04 * (0.5 + 0.5 * std::cos(0.3 * t));
    f.gripper_open = f.gripper_open_amount > 0.9 * 0.04 ? 1 : 0;
    for (int j = 0; j < 7; ++j) {
      f.joint_positions[j] = 0.1 * j + 0.01 * t + 1e-3 * index;
      f.joint_velocities[j] = 0.01 * std::cos(0.1 * t + j);
    }
    f.finger_positions = {f.gripper_open_amount, f.gripper_open_amount};
    f.sim_state.resize(state_size);
    for (int i = 0; i < state_size; ++i) {
      f.sim_state[i] = i == 0 ? f.time : std::sin(0.37 * i + 0.05 * t + index) * (1 + Unit(t, i));
    }
    f.skill_index = t < half ? 0 : 1;
    if (has_images[t]) {
      for (size_t c = 0; c < info.cameras.size(); ++c) {
        f.cameras.push_back(RenderCamera(info.cameras[c], static_cast<int>(c), t, index));
      }
    }
    ep.frames.push_back(std::move(f));
  }
  ep.subtask_end_frames = {std::max(half - 1, 0), num_frames - 1};
  return ep;
}

}  // namespace decobench::dataset
