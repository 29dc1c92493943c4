// Strict loading of task files: a valid minimal file, template substitution, and a table of
// malformed files that must each fail with file, line and field in the message.
#include <decobench/config.h>
#include <decobench/task/task_spec.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

namespace decobench::task {
namespace {

namespace fs = std::filesystem;

fs::path DataDir() { return fs::path(DECOBENCH_TEST_DATA_DIR) / "task"; }

TEST(TemplateTest, PlaceholdersAndSubstitution) {
  EXPECT_EQ(Placeholders("put {object} in the {o} drawer"),
            (std::vector<std::string>{"object", "o"}));
  EXPECT_TRUE(Placeholders("no fields").empty());
  EXPECT_EQ(TrySubstitute("drawer_{o}_joint", {{"o", "top"}}).value(), "drawer_top_joint");
  std::string missing;
  EXPECT_FALSE(TrySubstitute("{o0} and {o1}", {{"o0", "top"}}, &missing).has_value());
  EXPECT_EQ(missing, "o1");
  EXPECT_FALSE(TrySubstitute("{o", {{"o", "top"}}).has_value());
  EXPECT_TRUE(IsIdentifier("put_two_in_same"));
  EXPECT_FALSE(IsIdentifier("Put"));
  EXPECT_FALSE(IsIdentifier("2a"));
  EXPECT_FALSE(IsIdentifier(""));
}

TEST(TaskSpecTest, LoadsMinimalTask) {
  TaskSpec spec = TaskRegistry::LoadFile(DataDir() / "good" / "minimal_task.yaml");
  EXPECT_EQ(spec.id, "minimal_task");
  EXPECT_EQ(spec.kind, TaskKind::kAtomic);
  EXPECT_EQ(spec.skill, "open_drawer");
  ASSERT_EQ(spec.num_variations(), 2);
  EXPECT_EQ(spec.VariationIndex("top"), 1);
  EXPECT_THROW(spec.VariationIndex("left"), std::out_of_range);
  EXPECT_THROW(spec.FieldsOf(2), std::out_of_range);
  EXPECT_EQ(spec.Instructions(1), std::vector<std::string>{"open the top drawer"});
  ASSERT_EQ(spec.detail->success.size(), 1u);
  EXPECT_EQ(spec.detail->success[0].name, "joint_above");
  EXPECT_DOUBLE_EQ(spec.detail->success[0].args.at("value").number, 0.15);
  ASSERT_EQ(spec.detail->initial_state.fixtures.size(), 1u);
  EXPECT_DOUBLE_EQ(spec.detail->initial_state.fixtures[0].yaw->max, 3.5343);
  EXPECT_EQ(spec.detail->initial_state.park.size(), 3u);
}

TEST(TaskSpecTest, ParamsAreDefaultsThatStepsMayOverride) {
  const std::string yaml = R"(
id: put_thing
kind: atomic
domain: drawer
scene: drawer
skill: put_in_opened_drawer
params: {object: block_a}
variations:
  - {name: top, o: top}
instructions: ["put the {object} in the {o} drawer"]
initial_state: {park: [block_a, block_b, jello]}
success:
  - {predicate: inside_region, body: "{object}", region: "drawer_{o}_region"}
)";
  TaskSpec spec = TaskRegistry::LoadText(yaml, "put_thing.yaml");
  EXPECT_EQ(spec.FieldsOf(0), (Fields{{"o", "top"}, {"object", "block_a"}}));
  EXPECT_EQ(spec.InstructionsFor({{"o", "bottom"}, {"object", "block_b"}}),
            std::vector<std::string>{"put the block_b in the bottom drawer"});
  EXPECT_THROW(spec.InstructionsFor({{"o", "bottom"}}), std::invalid_argument);
}

TEST(TaskSpecTest, ErrorCarriesStructuredLocation) {
  try {
    TaskRegistry::LoadFile(DataDir() / "bad" / "unknown_kind.yaml");
    FAIL() << "expected TaskSpecError";
  } catch (const TaskSpecError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.column(), 7);
    EXPECT_EQ(e.field(), "kind");
    EXPECT_THAT(e.problem(), testing::HasSubstr("composite"));
    EXPECT_THAT(e.problem(), testing::HasSubstr("atomic, source, long_horizon"));
  }
}

TEST(TaskSpecTest, MissingFileIsATaskSpecError) {
  EXPECT_THROW(TaskRegistry::LoadFile(DataDir() / "no_such_task.yaml"), TaskSpecError);
  EXPECT_THROW(TaskRegistry::Load(DataDir() / "no_such_folder"), TaskSpecError);
}

TEST(TaskSpecTest, MissingSceneIsReportedAtTheSceneField) {
  TaskSpec spec = TaskRegistry::LoadText(
      "id: x\nkind: atomic\ndomain: drawer\nscene: attic\nskill: s\nvariations: [{name: a}]\n"
      "instructions: [go]\ninitial_state: {}\nsuccess: [{predicate: resting, body: b}]\n",
      "x.yaml");
  try {
    LoadSceneModel(spec, kAssetDir);
    FAIL() << "expected TaskSpecError";
  } catch (const TaskSpecError& e) {
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.field(), "scene");
    EXPECT_THAT(e.problem(), testing::HasSubstr("drawer"));  // lists the shipped scenes
  }
}

// One malformed file, the line its error must point at and the field path it must name.
struct BadCase {
  std::string file;  // under tests/data/task/bad
  int line;
  std::string field;
  std::string problem;  // a phrase the message must contain
};

std::ostream& operator<<(std::ostream& os, const BadCase& c) { return os << c.file; }

class BadTaskFileTest : public testing::TestWithParam<BadCase> {};

// Loads the file together with the shipped tasks (so chains and duplicate ids are checked) and
// binds every task of the file against its scene.
void LoadAndBind(const fs::path& file) {
  TaskRegistry registry = TaskRegistry::Load({fs::path(kTaskDir), file});
  for (const TaskSpec& spec : registry.tasks()) {
    if (spec.file != file) continue;
    BoundTask bound(spec, LoadSceneModel(spec, kAssetDir));
  }
}

TEST_P(BadTaskFileTest, FailsWithFileLineAndField) {
  const BadCase& c = GetParam();
  const fs::path file = DataDir() / "bad" / c.file;
  ASSERT_TRUE(fs::exists(file)) << file;
  try {
    LoadAndBind(file);
    FAIL() << c.file << " loaded and bound without an error";
  } catch (const TaskSpecError& e) {
    const std::string message = e.what();
    EXPECT_THAT(message, testing::HasSubstr(fs::path(c.file).filename().string())) << message;
    EXPECT_THAT(message, testing::HasSubstr(":" + std::to_string(c.line) + ":")) << message;
    EXPECT_EQ(e.line(), c.line) << message;
    EXPECT_EQ(e.field(), c.field) << message;
    EXPECT_THAT(message, testing::HasSubstr(c.field)) << message;
    EXPECT_THAT(message, testing::HasSubstr(c.problem)) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Malformed, BadTaskFileTest,
    testing::Values(
        BadCase{"unknown_key.yaml", 10, "instrucions", "did you mean 'instructions'"},
        BadCase{"missing_id.yaml", 2, "id", "missing required field 'id'"},
        BadCase{"wrong_type.yaml", 15, "initial_state.min_distance", "expected a finite number"},
        BadCase{"bad_range.yaml", 14, "initial_state.fixtures[0].yaw", "min > max"},
        BadCase{"bad_range_arity.yaml", 14, "initial_state.fixtures[0].x", "two numbers"},
        BadCase{"unknown_predicate.yaml", 17, "success[0].predicate", "did you mean 'joint_above'"},
        BadCase{"unknown_kind.yaml", 3, "kind", "unknown kind 'composite'"},
        BadCase{"unbound_template.yaml", 12, "instructions[1]", "{drawer}"},
        BadCase{"unknown_joint.yaml", 17, "success[0].joint", "unknown joint 'drawer_bottom_slider'"},
        BadCase{"non_free_object.yaml", 16, "initial_state.objects[0].body", "not a free body"},
        BadCase{"non_mocap_fixture.yaml", 14, "initial_state.fixtures[0].body", "not a mocap body"},
        BadCase{"dup/open_drawer.yaml", 2, "id", "duplicate id 'open_drawer'"},
        BadCase{"unknown_chain_task.yaml", 13, "chain[1].task", "did you mean 'close_drawer'"},
        BadCase{"bad_syntax.yaml", 14, "yaml", "YAML syntax error"},
        BadCase{"predicate_missing_arg.yaml", 17, "success[0].value", "needs 'value'"},
        BadCase{"predicate_unknown_arg.yaml", 17, "success[0].body", "has no argument 'body'"},
        BadCase{"chain_no_variation.yaml", 12, "chain[0].o", "matches no variation"},
        BadCase{"id_mismatch.yaml", 2, "id", "does not match the file name"},
        BadCase{"duplicate_key.yaml", 6, "scene", "duplicate key 'scene'"},
        BadCase{"quoted_number.yaml", 17, "success[0].value", "remove the quotes"},
        BadCase{"skill_in_long_horizon.yaml", 6, "skill", "remove `skill`"},
        BadCase{"unplaced_free_body.yaml", 12, "initial_state", "free body 'jello' of scene drawer is neither placed"},
        BadCase{"joint_out_of_range.yaml", 16, "initial_state.joints[0].value", "outside joint"},
        BadCase{"inconsistent_variations.yaml", 9, "variations[1]", "the same fields"},
        BadCase{"region_not_box.yaml", 16, "initial_state.objects[0].region", "not a box"},
        BadCase{"unquoted_template.yaml", 17, "success[0].joint", "must be quoted"},
        BadCase{"negative_margin.yaml", 16, "initial_state.objects[0].margin", "outside the allowed range 0 to 1"},
        BadCase{"empty_success.yaml", 16, "success", "at least one success predicate"},
        BadCase{"bad_paper_task.yaml", 4, "paper_task", "expected true or false, got 'maybe'"},
        BadCase{"perturbation_unknown_joint.yaml", 20, "perturbations[0].set_joint.joint",
                "unknown joint 'drawer_bottom_slider'"},
        BadCase{"perturbation_unknown_body.yaml", 20, "perturbations[0].move_body.body",
                "unknown body 'block_z'"},
        BadCase{"perturbation_fixed_body.yaml", 20, "perturbations[0].move_body.body",
                "not a free body"},
        BadCase{"perturbation_two_effects.yaml", 21, "perturbations[0].open_gripper",
                "one effect; 'set_joint' and 'open_gripper' are both given"},
        BadCase{"perturbation_no_trigger.yaml", 19, "perturbations[0]", "needs a trigger"},
        BadCase{"perturbation_fractional_skill.yaml", 19, "perturbations[0].after_skill",
                "whole number"},
        BadCase{"perturbation_joint_out_of_range.yaml", 20,
                "perturbations[0].set_joint.value", "outside joint"}),
    [](const testing::TestParamInfo<BadCase>& info) {
      std::string name = fs::path(info.param.file).replace_extension().string();
      std::replace(name.begin(), name.end(), '/', '_');
      return name;
    });

TEST(BadTaskFileTest, EveryBadFileIsInTheTable) {
  // A new fixture under bad/ must be added to the table above (and vice versa).
  size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(DataDir() / "bad")) {
    if (entry.path().extension() == ".yaml") ++files;
  }
  EXPECT_EQ(files, 36u);
}

}  // namespace
}  // namespace decobench::task
