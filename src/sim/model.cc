#include <decobench/sim/model.h>

#include <fmt/format.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <fstream>
#include <mutex>
#include <utility>
#include <sstream>

namespace decobench::sim {
namespace {

// MuJoCo's loader keeps global state (the "last XML"), so loads are serialised.
std::mutex& LoadMutex() {
  static std::mutex mutex;
  return mutex;
}

[[noreturn]] void ThrowOnMujocoError(const char* message) {
  throw MujocoError(fmt::format("MuJoCo error: {}", message));
}

// Warnings are recorded, never printed: the compiler's make a load fail, the simulator's make
// Simulation::CheckWarnings fail. Throwing from inside mj_step would leave mjData half-updated.
thread_local std::string last_warning;

void RecordMujocoWarning(const char* message) { last_warning = message; }

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// Saves the text MuJoCo compiled last (includes inlined) so datasets can carry the scene.
std::string SaveLastXml(const mjModel* model) {
  std::filesystem::path tmp = std::filesystem::temp_directory_path() /
                              fmt::format("decobench_last_{}_{}.xml", getpid(),
                                          reinterpret_cast<std::uintptr_t>(model));
  std::array<char, 1000> error{};
  std::string xml;
  if (mj_saveLastXML(tmp.c_str(), model, error.data(), error.size())) xml = ReadFile(tmp);
  std::filesystem::remove(tmp);
  return xml;
}

}  // namespace

std::string TakeLastMujocoWarning() { return std::exchange(last_warning, {}); }

void InstallMujocoErrorHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = ThrowOnMujocoError;
    mju_user_warning = RecordMujocoWarning;
  });
}

Model::Model(mjModel* model, std::string xml, std::string source)
    : model_(model), xml_(std::move(xml)), source_(std::move(source)) {}

Model::~Model() { mj_deleteModel(model_); }

std::shared_ptr<const Model> Model::FromFile(const std::filesystem::path& path) {
  InstallMujocoErrorHandlers();
  if (!std::filesystem::exists(path)) {
    throw MujocoError(fmt::format("{}: model file not found", path.string()));
  }
  std::array<char, 2000> error{};
  mjModel* model = nullptr;
  std::string xml;
  {
    std::lock_guard lock(LoadMutex());
    last_warning.clear();
    try {
      model = mj_loadXML(path.c_str(), nullptr, error.data(), error.size());
    } catch (const MujocoError& e) {
      throw MujocoError(fmt::format("{}: {}", path.string(), e.what()));
    }
    if (model) xml = SaveLastXml(model);
  }
  if (!model) {
    throw MujocoError(fmt::format("{}: failed to load MJCF: {}", path.string(), error.data()));
  }
  if (!last_warning.empty() || error[0] != '\0') {
    mj_deleteModel(model);
    throw MujocoError(fmt::format("{}: MuJoCo compiler warning: {}", path.string(),
                                  last_warning.empty() ? error.data() : last_warning));
  }
  return std::shared_ptr<const Model>(new Model(model, std::move(xml), path.string()));
}

std::shared_ptr<const Model> Model::FromXmlString(const std::string& xml,
                                                  const std::filesystem::path& base_dir,
                                                  const std::string& label) {
  // MuJoCo 2.2 resolves <include> relative to the main file, so the text is written next to
  // `base_dir` under a unique hidden name and removed right after compiling.
  static std::atomic<int> counter{0};
  std::filesystem::path tmp =
      base_dir / fmt::format(".decobench_gen_{}_{}.xml", getpid(), counter++);
  {
    std::ofstream out(tmp);
    if (!out) {
      throw MujocoError(fmt::format("{}: cannot write temporary MJCF in {}", label,
                                    base_dir.string()));
    }
    out << xml;
  }
  try {
    auto model = FromFile(tmp);
    std::filesystem::remove(tmp);
    const_cast<Model&>(*model).source_ = label;
    return model;
  } catch (const MujocoError& e) {
    std::filesystem::remove(tmp);
    std::string message = e.what();
    auto pos = message.find(tmp.string());
    if (pos != std::string::npos) message.replace(pos, tmp.string().size(), label);
    throw MujocoError(message);
  }
}

int Model::FindId(mjtObj type, std::string_view name) const {
  return mj_name2id(model_, type, std::string(name).c_str());
}

int Model::Id(mjtObj type, std::string_view name) const {
  int id = FindId(type, name);
  if (id < 0) {
    throw MujocoError(fmt::format("{}: no {} named '{}'", source_,
                                  mju_type2Str(type), name));
  }
  return id;
}

std::string Model::Name(mjtObj type, int id) const {
  const char* name = mj_id2name(model_, type, id);
  return name ? name : "";
}

}  // namespace decobench::sim
