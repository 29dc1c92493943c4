// Success predicates: one registry by name, each entry declaring its arguments (checked when a
// task file is loaded) and a factory that binds it to a scene model (names resolved to ids).
#pragma once

#include <decobench/sim/simulation.h>
#include <decobench/task/strict_yaml.h>
#include <decobench/task/template.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace decobench::task {

// A success predicate bound to one variation (names resolved to model ids). Evaluate it on a
// state whose derived quantities are current (after Simulation::Forward or Step).
class Predicate {
 public:
  virtual ~Predicate() = default;
  // True when the predicate holds in the simulation's current state.
  virtual bool Holds(const sim::Simulation& sim) const = 0;
  // Human-readable form with the measured value, e.g. "joint drawer_top_joint = 0.031 < 0.03".
  virtual std::string Explain(const sim::Simulation& sim) const = 0;
};

enum class ArgType { kString, kStringList, kNumber };

// One argument a predicate accepts.
struct ArgSpec {
  std::string name;
  ArgType type = ArgType::kString;
  bool required = true;
  double default_number = 0.0;  // for optional kNumber arguments
  std::string doc;
};

// One predicate use in a task file, checked against its ArgSpecs (templates unexpanded).
struct PredicateSpec {
  std::string name;
  SourceMark mark;
  std::string path;  // e.g. "success[0]"
  struct Arg {
    ArgType type = ArgType::kString;
    LocatedString text;                // kString
    std::vector<LocatedString> list;   // kStringList
    double number = 0.0;               // kNumber
    SourceMark mark;
    std::string path;
  };
  std::map<std::string, Arg> args;  // every declared argument (optional ones defaulted)
};

// Resolves the names of one task variation against a compiled model; every failure is a
// TaskSpecError at the file position of the offending string.
class BindContext {
 public:
  // `variation` names the variation in error messages ("" for none).
  BindContext(const sim::Model& model, std::filesystem::path file, Fields fields,
              std::string variation);

  // The model names are resolved in.
  const sim::Model& model() const { return model_; }
  // The fields templates are substituted with.
  const Fields& fields() const { return fields_; }
  // The string with the fields substituted.
  std::string Resolve(const LocatedString& s) const;
  // Model id of a named joint; unknown names raise TaskSpecError listing candidates.
  int Joint(const LocatedString& s) const { return Id(mjOBJ_JOINT, s); }
  // Model id of a named body.
  int Body(const LocatedString& s) const { return Id(mjOBJ_BODY, s); }
  // Model id of a named site.
  int Site(const LocatedString& s) const { return Id(mjOBJ_SITE, s); }
  // Id of a named object of `type`; unknown names raise TaskSpecError listing candidates.
  int Id(mjtObj type, const LocatedString& s) const;
  // A box site usable as a region; other site types raise TaskSpecError.
  int BoxSite(const LocatedString& s) const;
  // A one-dof (slide or hinge) joint; other joint types raise TaskSpecError.
  int ScalarJoint(const LocatedString& s) const;
  // Throws TaskSpecError at `mark`/`path`, naming the variation.
  [[noreturn]] void Fail(const SourceMark& mark, const std::string& path,
                         const std::string& problem) const;

 private:
  const sim::Model& model_;
  std::filesystem::path file_;
  Fields fields_;
  std::string variation_;
};

// The arguments of one predicate use, bound for one variation.
class BoundArgs {
 public:
  BoundArgs(const PredicateSpec& spec, const BindContext& context)
      : spec_(spec), context_(context) {}

  // The variation's bind context.
  const BindContext& context() const { return context_; }
  // The model the predicate is bound to.
  const sim::Model& model() const { return context_.model(); }
  // Numeric argument `name`.
  double Number(const std::string& name) const;
  // A one-dof joint named by argument `name`.
  int ScalarJoint(const std::string& name) const;
  // A body named by argument `name`.
  int Body(const std::string& name) const;
  // The bodies named by list argument `name` (no duplicates).
  std::vector<int> Bodies(const std::string& name) const;
  // A box-site region named by argument `name`.
  int Region(const std::string& name) const;
  // The box-site regions named by list argument `name` (no duplicates).
  std::vector<int> Regions(const std::string& name) const;
  // Throws TaskSpecError at argument `name`.
  [[noreturn]] void Fail(const std::string& name, const std::string& problem) const;

 private:
  const PredicateSpec::Arg& Arg(const std::string& name, ArgType type) const;
  const PredicateSpec& spec_;
  const BindContext& context_;
};

using PredicateFactory = std::function<std::unique_ptr<Predicate>(const BoundArgs&)>;

// A registered predicate: its name, documentation, arguments and factory.
struct PredicateInfo {
  std::string name;
  std::string doc;
  std::vector<ArgSpec> args;
  PredicateFactory factory;
};

// Every predicate task files may use. Adding a predicate is one entry in predicate.cc.
class PredicateRegistry {
 public:
  // The process-wide registry with the built-in predicates.
  static const PredicateRegistry& Instance();
  // The entry for `name`, or nullptr.
  const PredicateInfo* Find(const std::string& name) const;
  // Every entry, in registration order.
  const std::vector<PredicateInfo>& entries() const { return entries_; }
  // Registered names, in registration order.
  std::vector<std::string> Names() const;

 private:
  PredicateRegistry();
  std::vector<PredicateInfo> entries_;
};

// Reads one predicate map ({predicate: name, ...args}) strictly against the registry.
PredicateSpec ParsePredicate(const YamlReader& reader, const YAML::Node& node,
                             const std::string& path);
// Binds a parsed predicate for one variation.
std::unique_ptr<Predicate> BindPredicate(const PredicateSpec& spec, const BindContext& context);
// Parses and binds a predicate from YAML text, e.g. "{predicate: resting, body: block_a}";
// errors are TaskSpecErrors labelled "<predicate>".
std::unique_ptr<Predicate> MakePredicate(const std::string& yaml, const sim::Model& model,
                                         const Fields& fields = {});

// True when `body`'s frame origin lies inside box site `site` (in the site's frame, inclusive).
bool InsideBoxSite(const mjModel* m, const mjData* d, int body, int site);
// True when `body` touches both finger bodies (or their descendants) in the current contacts.
bool TouchesBoth(const mjModel* m, const mjData* d, int body, int finger_a, int finger_b);

}  // namespace decobench::task
