// The pickle writer (exact opcodes; what CPython makes of them) and the RLBench export: encodings,
// camera conventions, the folder layout of a synthetic dataset, and every bad input refused with
// nothing written.
#include <decobench/cli/export_command.h>
#include <decobench/config.h>
#include <decobench/dataset/dataset_reader.h>
#include <decobench/dataset/dataset_writer.h>
#include <decobench/dataset/synthetic.h>
#include <decobench/export/pickle_writer.h>
#include <decobench/export/rlbench_export.h>
#include <decobench/render/png_io.h>
#include <decobench/task/task_spec.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "../cli/cli_run.h"

namespace decobench::exporter {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path FreshDir(const std::string& name) {
  auto dir =
      fs::path(testing::TempDir()) / ("rlbench_export_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string Bytes(const char* data, size_t n) { return std::string(data, n); }

TEST(PickleWriterTest, ScalarsAreCPythonsProtocol3Opcodes) {
  auto one = [](auto push) {
    PickleWriter w;
    push(w);
    return w.Finish();
  };
  EXPECT_EQ(one([](PickleWriter& w) { w.None(); }), Bytes("\x80\x03N.", 4));
  EXPECT_EQ(one([](PickleWriter& w) { w.Bool(true); }), Bytes("\x80\x03\x88.", 4));
  EXPECT_EQ(one([](PickleWriter& w) { w.Int(1); }), Bytes("\x80\x03K\x01.", 5));
  EXPECT_EQ(one([](PickleWriter& w) { w.Int(300); }), Bytes("\x80\x03M\x2c\x01.", 6));
  EXPECT_EQ(one([](PickleWriter& w) { w.Int(-1); }), Bytes("\x80\x03J\xff\xff\xff\xff.", 8));
  EXPECT_EQ(one([](PickleWriter& w) { w.Int(1LL << 40); }),
            Bytes("\x80\x03\x8a\x08\x00\x00\x00\x00\x00\x01\x00\x00.", 13));
  EXPECT_EQ(one([](PickleWriter& w) { w.Float(1.5); }),
            Bytes("\x80\x03G\x3f\xf8\x00\x00\x00\x00\x00\x00.", 12));
  EXPECT_EQ(one([](PickleWriter& w) { w.String("ab"); }), Bytes("\x80\x03X\x02\x00\x00\x00"
                                                                "ab.",
                                                                10));
  EXPECT_EQ(one([](PickleWriter& w) { w.Bytes("b"); }), Bytes("\x80\x03"
                                                              "C\x01"
                                                              "b.",
                                                              6));
}

TEST(PickleWriterTest, GlobalsAreMemoised) {
  PickleWriter w;
  w.Mark();
  w.Global("m", "C");
  w.Global("m", "C");
  w.TupleFromMark();
  EXPECT_EQ(w.Finish(), Bytes("\x80\x03(cm\nC\nq\x00h\x00t.", 14));
}

TEST(PickleWriterTest, ArrayDataMustMatchItsShape) {
  PickleWriter w;
  EXPECT_THROW(w.NdArray(NumpyType::kFloat64, {2, 3}, std::string(40, '\0')),
               std::invalid_argument);
}

// CPython reads what the writer makes: nested containers, an instance of a named class, numpy
// arrays of each type with their shapes and values.
TEST(PickleWriterTest, Python3UnpicklesItWithNumpy) {
  if (!fs::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3";
  PickleWriter w;
  w.EmptyDict();
  w.Mark();
  w.String("list");
  w.EmptyList();
  w.Mark();
  w.Int(-7);
  w.Float(0.25);
  w.None();
  w.Bool(false);
  w.String("drawer \xc3\xa9");
  w.AppendsFromMark();
  w.String("f8");
  w.Float64Array({2, 2}, {1.0, 2.0, 3.0, 4.0});
  w.String("u1");
  w.NdArray(NumpyType::kUint8, {3}, std::string("\x01\x02\xff", 3));
  const std::int32_t ints[2] = {-5, 70000};
  w.String("i4");
  w.NdArray(NumpyType::kInt32, {2}, std::string(reinterpret_cast<const char*>(ints), 8));
  w.String("scalar");
  w.Float64Array({}, {1.0});
  w.String("object");
  w.BeginObject("collections", "OrderedDict");
  w.EmptyDict();
  w.Mark();
  w.SetItemsFromMark();
  w.EndObject();
  w.SetItemsFromMark();
  const fs::path file = FreshDir("python") / "x.pkl";
  std::ofstream(file, std::ios::binary) << w.Finish();
  const std::string script =
      "import pickle,sys; d=pickle.load(open(sys.argv[1],'rb')); "
      "print(d['list']); "
      "print([(k, type(d[k]).__name__, str(d[k].dtype), d[k].shape, d[k].tolist()) "
      "for k in ['f8','u1','i4','scalar']]); print(type(d['object']).__name__)";
  FILE* pipe =
      popen(("/usr/bin/python3 -c \"" + script + "\" " + file.string() + " 2>&1").c_str(), "r");
  std::string out;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof(buffer), pipe)) out.append(buffer, n);
  ASSERT_EQ(pclose(pipe), 0) << out;
  EXPECT_EQ(out,
            "[-7, 0.25, None, False, 'drawer \xc3\xa9']\n"
            "[('f8', 'ndarray', 'float64', (2, 2), [[1.0, 2.0], [3.0, 4.0]]), "
            "('u1', 'ndarray', 'uint8', (3,), [1, 2, 255]), "
            "('i4', 'ndarray', 'int32', (2,), [-5, 70000]), "
            "('scalar', 'ndarray', 'float64', (), 1.0)]\n"
            "OrderedDict\n");
}

TEST(RlbenchEncodingTest, DepthIsNormalisedBetweenNearAndFarIn24Bits) {
  // 2.1f is not 2.1: depth at the float image's far is background, exactly 1.0 as in RLBench.
  const std::vector<float> depth = {0.1f, 2.1f, 1.1f, 5.0f, 0.0f, std::nanf("")};
  const std::vector<std::uint8_t> rgb = EncodeDepthRgb(depth, 0.1, 2.1);
  EXPECT_EQ(EncodeDepthRgb({1.5f}, 0.5, 2.5), (std::vector<std::uint8_t>{128, 0, 0}));
  const std::vector<std::uint8_t> expected = {0,   0, 0, 255, 255, 255,  // near, far
                                              128, 0, 0, 255, 255, 255,  // half way, beyond far
                                              0,   0, 0, 0,   0,   0};   // below near, NaN
  EXPECT_EQ(rgb, expected);
  // Decoding gives the depth back to far below a millimetre.
  const std::vector<float> fine = {0.7345f};
  const std::vector<std::uint8_t> code = EncodeDepthRgb(fine, 0.1, 3.6);
  const double d = 0.1 + (code[0] * 65536.0 + code[1] * 256.0 + code[2]) / kRlbenchDepthScale * 3.5;
  EXPECT_NEAR(d, 0.7345, 1e-6);
  EXPECT_THROW(EncodeDepthRgb(fine, 1.0, 1.0), std::invalid_argument);
}

TEST(RlbenchEncodingTest, MaskHandlesAreGeomIdPlusOneLowByteInRed) {
  const std::vector<std::uint8_t> rgb = EncodeMaskRgb({-1, 0, 300});
  EXPECT_EQ(rgb, (std::vector<std::uint8_t>{0, 0, 0, 1, 0, 0, 0x2d, 0x01, 0}));
}

TEST(RlbenchEncodingTest, CameraConventionsUnprojectToTheSameWorldPoint) {
  Eigen::Matrix3d k;
  k << 110.0, 0, 64.0, 0, 110.0, 64.0, 0, 0, 1;
  Eigen::Matrix4d e = Eigen::Matrix4d::Identity();
  e.topLeftCorner<3, 3>() =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -1.0, 0.5).normalized()).toRotationMatrix();
  e.topRightCorner<3, 1>() = Eigen::Vector3d(0.4, -0.2, 1.3);
  const double u = 17, v = 90, depth = 0.83;
  const Eigen::Vector3d cam((u - k(0, 2)) / k(0, 0) * depth, (v - k(1, 2)) / k(1, 1) * depth,
                            depth);
  const Eigen::Vector3d ours = e.topLeftCorner<3, 3>() * cam + e.topRightCorner<3, 1>();
  // PyRep: world = inverse([K [R^T | -R^T C]; 0 0 0 1]) (u d, v d, d, 1).
  const Eigen::Matrix3d kr = RlbenchIntrinsics(k);
  const Eigen::Matrix4d er = RlbenchExtrinsics(e);
  EXPECT_LT(kr(0, 0), 0);
  Eigen::Matrix<double, 3, 4> world_to_cam;
  world_to_cam << er.topLeftCorner<3, 3>().transpose(),
      -er.topLeftCorner<3, 3>().transpose() * er.topRightCorner<3, 1>();
  Eigen::Matrix4d projection = Eigen::Matrix4d::Identity();
  projection.topRows<3>() = kr * world_to_cam;
  const Eigen::Vector4d theirs =
      projection.inverse() * Eigen::Vector4d(u * depth, v * depth, depth, 1);
  EXPECT_LT((theirs.head<3>() - ours).norm(), 1e-9);
}

TEST(RlbenchEncodingTest, PoseMatrix) {
  const Eigen::Matrix4d m = PoseMatrix({1, 2, 3, 0, 0, std::sin(M_PI / 4), std::cos(M_PI / 4)});
  EXPECT_NEAR(m(0, 1), -1.0, 1e-12);  // 90 degrees about z
  EXPECT_NEAR(m(1, 0), 1.0, 1e-12);
  EXPECT_EQ(m(2, 3), 3.0);
}

// A two-variation synthetic dataset of `frames` frames per episode, written under `dir`.
fs::path WriteSynthetic(const fs::path& dir, bool keyframes_only = false,
                        const std::string& task_id = "synthetic_task") {
  const dataset::DatasetInfo info = dataset::SyntheticInfo(task_id, 4, 16, 12, keyframes_only);
  {
    dataset::DatasetWriter writer(dir, info);
    for (int i = 0; i < 3; ++i) {
      dataset::Episode ep = dataset::SyntheticEpisode(info, i, 10, 3, 8);
      ep.variation = i == 1 ? 1 : 0;
      ep.success = true;
      ep.instruction =
          i == 2 ? "open the drawer" : (i == 1 ? "open the top drawer" : "pull the drawer open");
      writer.WriteEpisode(ep);
    }
    writer.Finalize(/*remove_episode_files=*/true);
  }
  return dir / (task_id + ".hdf5");
}

TEST(RlbenchExportTest, WritesRlbenchsLayout) {
  const fs::path root = FreshDir("layout");
  const fs::path file = WriteSynthetic(root / "demos");
  RlbenchExportOptions options;
  options.inputs = {root / "demos"};
  options.out_dir = root / "out";
  const RlbenchExportSummary s = ExportRlbench(options);
  EXPECT_EQ(s.tasks, 1);
  EXPECT_EQ(s.variations, 2);
  EXPECT_EQ(s.episodes, 3);
  EXPECT_EQ(s.frames, 30);
  const fs::path task = root / "out" / "synthetic_task";
  // Variation 0 has demos 0 and 2 as episodes 0 and 1; variation 1 has demo 1 as episode 0.
  EXPECT_TRUE(fs::exists(task / "variation0" / "episodes" / "episode1" / "low_dim_obs.pkl"));
  EXPECT_TRUE(fs::exists(task / "variation1" / "episodes" / "episode0" / "low_dim_obs.pkl"));
  EXPECT_FALSE(fs::exists(task / "variation1" / "episodes" / "episode1"));
  for (const char* f : {"variation_descriptions.pkl", "variation_number.pkl"}) {
    EXPECT_TRUE(fs::exists(task / "variation0" / f));
    EXPECT_TRUE(fs::exists(task / "variation0" / "episodes" / "episode0" / f));
  }
  EXPECT_EQ(test::ReadFile(task / "variation0" / "variation_descriptions.pkl"),
            DescriptionsPickle({"pull the drawer open", "open the drawer"}));
  EXPECT_EQ(test::ReadFile(task / "variation1" / "variation_number.pkl"), IntPickle(1));

  dataset::DatasetReader reader(file);
  const dataset::Episode ep = reader.ReadEpisode(2);
  const fs::path episode = task / "variation0" / "episodes" / "episode1";
  for (size_t c = 0; c < reader.info().cameras.size(); ++c) {
    const dataset::CameraSpec& spec = reader.info().cameras[c];
    for (const char* kind : {"_rgb", "_depth", "_mask"}) {
      const fs::path folder = episode / (spec.name + kind);
      EXPECT_EQ(std::distance(fs::directory_iterator(folder), fs::directory_iterator()), 10)
          << folder;
    }
    const render::Image rgb = render::ReadPng(episode / (spec.name + "_rgb") / "7.png");
    EXPECT_EQ(rgb.data, ep.frames[7].cameras[c].rgb);
    const render::Image depth = render::ReadPng(episode / (spec.name + "_depth") / "7.png");
    EXPECT_EQ(depth.data, EncodeDepthRgb(ep.frames[7].cameras[c].depth, spec.near, spec.far));
    const render::Image mask = render::ReadPng(episode / (spec.name + "_mask") / "7.png");
    EXPECT_EQ(mask.data, EncodeMaskRgb(ep.frames[7].cameras[c].mask));
  }
  EXPECT_EQ(test::ReadFile(episode / "low_dim_obs.pkl"), LowDimPickle(reader.info(), ep, 0));
  // No temporary folder is left next to the export.
  for (const auto& entry : fs::directory_iterator(root)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

// With the task files, a variation is described by every instruction the task lists for it,
// when the episodes' instructions are among them; otherwise by the episodes' own.
TEST(RlbenchExportTest, VariationsAreDescribedByTheTasksInstructions) {
  const fs::path root = FreshDir("registry");
  WriteSynthetic(root / "demos", false, "open_drawer");
  const task::TaskRegistry registry = task::TaskRegistry::Load(fs::path(kTaskDir));
  RlbenchExportOptions options;
  options.inputs = {root / "demos"};
  options.out_dir = root / "out";
  options.registry = &registry;
  ExportRlbench(options);
  const fs::path task = root / "out" / "open_drawer";
  // Variation 1's only episode says "open the top drawer": not one of the middle drawer's.
  EXPECT_EQ(test::ReadFile(task / "variation1" / "variation_descriptions.pkl"),
            DescriptionsPickle({"open the top drawer"}));
  // Variation 0's episodes' "open the drawer" is not listed either; "pull the drawer open" too.
  EXPECT_EQ(test::ReadFile(task / "variation0" / "variation_descriptions.pkl"),
            DescriptionsPickle({"pull the drawer open", "open the drawer"}));

  const fs::path root2 = FreshDir("registry_listed");
  {
    const dataset::DatasetInfo info = dataset::SyntheticInfo("open_drawer", 4, 16, 12);
    dataset::DatasetWriter writer(root2 / "demos", info);
    dataset::Episode ep = dataset::SyntheticEpisode(info, 0, 10, 3, 8);
    ep.success = true;
    ep.variation = 0;
    ep.instruction = registry.Get("open_drawer").Instructions(0).at(1);
    writer.WriteEpisode(ep);
    writer.Finalize(true);
  }
  options.inputs = {root2 / "demos"};
  options.out_dir = root2 / "out";
  ExportRlbench(options);
  EXPECT_EQ(
      test::ReadFile(root2 / "out" / "open_drawer" / "variation0" / "variation_descriptions.pkl"),
      DescriptionsPickle(registry.Get("open_drawer").Instructions(0)));
}

TEST(RlbenchExportTest, AllVariationsIsPerActsLayout) {
  const fs::path root = FreshDir("all_variations");
  const fs::path file = WriteSynthetic(root / "demos");
  RlbenchExportOptions options;
  options.inputs = {file};
  options.out_dir = root / "out";
  options.all_variations = true;
  const RlbenchExportSummary s = ExportRlbench(options);
  EXPECT_EQ(s.episodes, 3);
  EXPECT_EQ(s.variations, 2);
  const fs::path task = root / "out" / "synthetic_task";
  EXPECT_EQ(std::distance(fs::directory_iterator(task), fs::directory_iterator()), 1);
  dataset::DatasetReader reader(file);
  for (int k = 0; k < 3; ++k) {  // episode k is demo k, with its own variation's pickles
    const fs::path ep = task / "all_variations" / "episodes" / ("episode" + std::to_string(k));
    const int variation = k == 1 ? 1 : 0;
    EXPECT_EQ(test::ReadFile(ep / "variation_number.pkl"), IntPickle(variation)) << k;
    EXPECT_EQ(test::ReadFile(ep / "low_dim_obs.pkl"),
              LowDimPickle(reader.info(), reader.ReadEpisode(k), variation));
  }
  EXPECT_EQ(test::ReadFile(task / "all_variations" / "episodes" / "episode1" /
                           "variation_descriptions.pkl"),
            DescriptionsPickle({"open the top drawer"}));
}

TEST(RlbenchExportTest, AnEmptyExistingOutputFolderIsUsed) {
  const fs::path root = FreshDir("empty_out");
  WriteSynthetic(root / "demos");
  fs::create_directories(root / "out");
  RlbenchExportOptions options;
  options.inputs = {root / "demos" / "synthetic_task.hdf5"};
  options.out_dir = (root / "out").string() + "/";  // a trailing slash names the same folder
  EXPECT_EQ(ExportRlbench(options).episodes, 3);
  EXPECT_TRUE(fs::exists(root / "out" / "synthetic_task" / "variation1" / "variation_number.pkl"));
}

TEST(RlbenchExportTest, AFolderWithOtherContentIsRefusedAndKept) {
  const fs::path root = FreshDir("busy_out");
  WriteSynthetic(root / "demos");
  fs::create_directories(root / "out" / "synthetic_task");
  std::ofstream(root / "out" / "synthetic_task" / "mine.txt") << "keep me";
  RlbenchExportOptions options;
  options.inputs = {root / "demos"};
  options.out_dir = root / "out";
  try {
    ExportRlbench(options);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr((root / "out").string()));
    EXPECT_THAT(e.what(), HasSubstr("not empty"));
  }
  EXPECT_EQ(test::ReadFile(root / "out" / "synthetic_task" / "mine.txt"), "keep me");
  EXPECT_EQ(std::distance(fs::directory_iterator(root / "out"), fs::directory_iterator()), 1);
}

TEST(RlbenchExportTest, ACorruptDatasetIsNamedAndNothingWritten) {
  const fs::path root = FreshDir("corrupt");
  WriteSynthetic(root / "demos");
  std::ofstream(root / "demos" / "broken.hdf5", std::ios::binary) << "this is not HDF5";
  RlbenchExportOptions options;
  options.inputs = {root / "demos"};
  options.out_dir = root / "out";
  try {
    ExportRlbench(options);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("broken.hdf5"));
    EXPECT_THAT(e.what(), HasSubstr("nothing was written"));
  }
  EXPECT_FALSE(fs::exists(root / "out"));
  for (const auto& entry : fs::directory_iterator(root)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

TEST(RlbenchExportTest, KeyframeOnlyImagesAreRefusedWithTheFix) {
  const fs::path root = FreshDir("keyframes_only");
  WriteSynthetic(root / "demos", /*keyframes_only=*/true);
  RlbenchExportOptions options;
  options.inputs = {root / "demos"};
  options.out_dir = root / "out";
  try {
    ExportRlbench(options);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("synthetic_task.hdf5"));
    EXPECT_THAT(e.what(), HasSubstr("--images all"));
  }
  EXPECT_FALSE(fs::exists(root / "out"));
}

TEST(RlbenchExportTest, MissingInputAndEmptyFolderAreNamed) {
  const fs::path root = FreshDir("missing");
  RlbenchExportOptions options;
  options.inputs = {root / "nowhere.hdf5"};
  options.out_dir = root / "out";
  EXPECT_THROW(
      {
        try {
          ExportRlbench(options);
        } catch (const std::invalid_argument& e) {
          EXPECT_THAT(e.what(), HasSubstr("nowhere.hdf5"));
          throw;
        }
      },
      std::invalid_argument);
  options.inputs = {root};
  EXPECT_THROW(ExportRlbench(options), std::invalid_argument);
  EXPECT_FALSE(fs::exists(root / "out"));
}

TEST(ExportCommandTest, UnknownFormatIsAClearErrorAndNonZeroExit) {
  const fs::path root = FreshDir("format");
  WriteSynthetic(root / "demos");
  const test::CliRun r =
      test::Decobench("export --format lerobot --in " + (root / "demos").string() + " --out " +
                      (root / "out").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("unknown --format 'lerobot'"));
  EXPECT_THAT(r.output, HasSubstr("rlbench"));
  EXPECT_FALSE(fs::exists(root / "out"));
}

TEST(ExportCommandTest, ExportsAndRefusesAnExistingExport) {
  const fs::path root = FreshDir("cli");
  WriteSynthetic(root / "demos");
  const std::string args = "export --format rlbench --in " + (root / "demos").string() + " --out " +
                           (root / "out").string();
  const test::CliRun first = test::Decobench(args);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_THAT(first.output, HasSubstr("3 episodes, 30 frames"));
  const std::string before = test::ReadFile(root / "out" / "synthetic_task" / "variation0" /
                                            "episodes" / "episode0" / "low_dim_obs.pkl");
  const test::CliRun second = test::Decobench(args);
  EXPECT_NE(second.exit_code, 0);
  EXPECT_THAT(second.output, HasSubstr("not empty"));
  EXPECT_EQ(test::ReadFile(root / "out" / "synthetic_task" / "variation0" / "episodes" /
                           "episode0" / "low_dim_obs.pkl"),
            before);
}

}  // namespace
}  // namespace decobench::exporter
