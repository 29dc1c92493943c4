// The worked example of the remote-policy protocol, in process: a nearest-demonstration replay
// policy that answers from atomic datasets. scripts/python/nearest_demo_policy.py is the same
// policy behind the Python reference server; both choose the same demonstration and return the
// same keyframes bit for bit, so an evaluation through the server and one in process end alike.
//
// It is a baseline, not a learned model: for the instruction it picks the demonstrations of the
// best-matching instruction (MatchInstruction over the datasets' instructions, then every demo of
// that task and variation); at the skill's first Act it compares the observation's segmentation
// masks with each candidate's first recorded masks and replays the nearest demonstration's
// keyframes open loop, holding the last one when they are used up. It generalises only as far
// as that demonstration's scene resembles the current one.
#pragma once

#include <decobench/dataset/episode.h>
#include <decobench/policy/policy.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace decobench::policy {

// Pixel bounding box of one geom in one camera's segmentation mask.
struct MaskBox {
  std::int32_t geom = 0;
  int row_min = 0, row_max = 0, col_min = 0, col_max = 0;
  bool operator==(const MaskBox& other) const = default;
};

// The mask boxes of one camera, sorted by geom id (background left out).
struct CameraMasks {
  std::string camera;
  int width = 0;
  int height = 0;
  std::vector<MaskBox> boxes;
};

// The boxes of every geom in a width x height mask (row-major geom ids, -1 = background).
CameraMasks MaskBoxes(const std::string& camera, int width, int height,
                      const std::vector<std::int32_t>& mask);

// Integer distance between two scenes' masks: over the cameras of `a` that `b` has with the
// same name and size, and over the geoms either shows there, the sum of |Δ| of the four box
// edges for a geom both show, or width + height for a geom only one shows. -1 when no camera is
// shared.
std::int64_t MaskDistance(const std::vector<CameraMasks>& a, const std::vector<CameraMasks>& b);

// One successful demonstration with what the policy needs of it.
struct DemoEntry {
  std::string file;  // dataset file name
  int episode = 0;
  std::string task;
  int variation = 0;
  std::string instruction;
  std::vector<CameraMasks> masks;  // of its first image frame
  std::vector<dataset::KeyframeAction> keyframes;
};

// The demonstrations of a folder of datasets.
struct DemoIndex {
  std::vector<DemoEntry> demos;  // files by name, episodes by index

  // Loads the successful demonstrations with keyframes and images of every *.hdf5 directly in
  // `folder`, in file-name order; throws std::runtime_error naming the folder or file when there
  // are none or a dataset is unreadable.
  static std::shared_ptr<const DemoIndex> Load(const std::filesystem::path& folder);
};

class NearestDemoPolicy : public Policy {
 public:
  explicit NearestDemoPolicy(std::shared_ptr<const DemoIndex> index);

  void ResetEpisode() override;
  // Matches the instruction against the demonstrations' instructions.
  void ResetSkill(const std::string& instruction) override;
  // At the skill's first call picks the nearest candidate; then its keyframes one per call.
  PolicyReply Act(const Observation& observation) override;
  std::string Name() const override { return "nearest_demo"; }

  // The demonstration being replayed (index into DemoIndex::demos), -1 before the first Act.
  int chosen() const { return chosen_; }

 private:
  std::shared_ptr<const DemoIndex> index_;
  std::string instruction_;
  std::vector<int> candidates_;
  int chosen_ = -1;
  std::size_t next_ = 0;
};

}  // namespace decobench::policy
