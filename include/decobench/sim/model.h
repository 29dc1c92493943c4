// RAII ownership of a compiled MuJoCo model and checked name -> id lookups.
#pragma once

#include <mujoco/mujoco.h>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

namespace decobench::sim {

// Raised for any MuJoCo load error, MuJoCo error callback or simulation warning.
class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An immutable compiled model. Shared by every Simulation built from it.
class Model {
 public:
  // Loads and compiles an MJCF file; throws MujocoError naming the file and the parser's message.
  static std::shared_ptr<const Model> FromFile(const std::filesystem::path& path);
  // Compiles MJCF text. Relative <include>s resolve against `base_dir`; `label` names it in errors.
  static std::shared_ptr<const Model> FromXmlString(const std::string& xml,
                                                    const std::filesystem::path& base_dir,
                                                    const std::string& label = "<generated>");

  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;
  ~Model();

  // The underlying MuJoCo model.
  const mjModel* get() const { return model_; }
  // The MJCF text the model was compiled from (with includes resolved by MuJoCo's saver).
  const std::string& xml() const { return xml_; }
  // Where the model came from, for error messages.
  const std::string& source() const { return source_; }

  // Id of a named object of type `type`; throws MujocoError naming the object and the model.
  int Id(mjtObj type, std::string_view name) const;
  // Id of a named object or -1 when absent.
  int FindId(mjtObj type, std::string_view name) const;
  int BodyId(std::string_view name) const { return Id(mjOBJ_BODY, name); }
  int JointId(std::string_view name) const { return Id(mjOBJ_JOINT, name); }
  int GeomId(std::string_view name) const { return Id(mjOBJ_GEOM, name); }
  int SiteId(std::string_view name) const { return Id(mjOBJ_SITE, name); }
  int CameraId(std::string_view name) const { return Id(mjOBJ_CAMERA, name); }
  int ActuatorId(std::string_view name) const { return Id(mjOBJ_ACTUATOR, name); }
  // Name of object `id` of `type`, or "" when unnamed.
  std::string Name(mjtObj type, int id) const;

 private:
  Model(mjModel* model, std::string xml, std::string source);
  mjModel* model_;
  std::string xml_;
  std::string source_;
};

using ModelPtr = std::shared_ptr<const Model>;

// Routes MuJoCo's global warning/error callbacks to exceptions instead of stdout or exit().
// Idempotent; every Model factory calls it.
void InstallMujocoErrorHandlers();

// The text of the last MuJoCo warning raised on this thread ("" if none), clearing it.
std::string TakeLastMujocoWarning();

}  // namespace decobench::sim
