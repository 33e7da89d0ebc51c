// The gripper's one field table (core/grasp/gripper.h) against everything it drives:
// the JSON parsing and echo, validation, the plan memo's key, and the documentation
// (README's gripper JSON, the OpenAPI Gripper and GripperInput schemas). A field added
// to the table and nowhere else must pass; one that some consumer misses must fail.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "api/request_json.h"
#include "core/common/errors.h"
#include "core/grasp/gripper.h"
#include "core/planning/planner.h"
#include "core/segmentation/segmentation.h"
#include "core/shapes/mesh_generators.h"

namespace quadgrasp::api {
namespace {

// The gripper with every value of `f` moved by 1 % (0 -> 1 mm): still in range and
// still within the rules between fields.
GripperParams nudged(const GripperField& f, GripperParams g = {}) {
  double* v = f.values(g);
  for (int i = 0; i < f.count(); ++i) v[i] = v[i] == 0 ? 0.001 : v[i] * 1.01;
  return g;
}

// The same value (or both absent: an optional field reads as NaN then).
bool same_values(const GripperField& f, const GripperParams& a, const GripperParams& b) {
  if (f.present(a) != f.present(b)) return false;
  if (!f.present(a)) return true;
  for (int i = 0; i < f.count(); ++i)
    if (f.values(a)[i] != f.values(b)[i]) return false;
  return true;
}

Json values_json(const GripperField& f, const GripperParams& g) {
  const double* v = f.values(g);
  if (f.count() == 1) return *v;
  return Json(std::vector<double>(v, v + f.count()));
}

std::string read_source(const std::string& path) {
  std::ifstream in(std::string(QUADGRASP_SOURCE_DIR) + "/" + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(GripperFields, EveryFieldIsParsedIntoItsMember) {
  for (const GripperField& f : gripper_fields()) {
    SCOPED_TRACE(f.name);
    const GripperParams want = nudged(f);
    ASSERT_NO_THROW(validate(want));
    const GripperParams got = parse_gripper(Json{{f.name, values_json(f, want)}});
    for (const GripperField& other : gripper_fields())
      EXPECT_TRUE(same_values(other, got, want)) << other.name;
  }
}

// max_grip_force: absent by default, left out of the echo, null reads as absent, and
// the memo key tells absence from any value (values() reads it as NaN).
TEST(GripperFields, AnOptionalFieldIsAbsentUntilGiven) {
  const GripperField* f = find_gripper_field("max_grip_force");
  ASSERT_NE(f, nullptr);
  EXPECT_TRUE(f->is_optional());
  const GripperParams defaults;
  EXPECT_FALSE(f->present(defaults));
  EXPECT_TRUE(std::isnan(f->values(defaults)[0]));
  EXPECT_FALSE(gripper_json(defaults).contains("max_grip_force"));
  EXPECT_NO_THROW(validate(defaults));
  EXPECT_FALSE(parse_gripper(Json{{"max_grip_force", nullptr}}).max_grip_force.has_value());
  const GripperParams given = parse_gripper(Json{{"max_grip_force", 40}});
  ASSERT_TRUE(given.max_grip_force.has_value());
  EXPECT_EQ(*given.max_grip_force, 40);
  EXPECT_EQ(gripper_json(given)["max_grip_force"], 40.0);
  EXPECT_EQ(f->range_text(), "must be a force in (0, 100000] N");
  for (const Json& bad : {Json(0), Json(-1), Json("40"), Json(2e5)})
    EXPECT_THROW(parse_gripper(Json{{"max_grip_force", bad}}), InputError) << bad;
}

TEST(GripperFields, EveryFieldIsEchoedInTableOrderAndReadsBack) {
  GripperParams g;
  for (const GripperField& f : gripper_fields()) g = nudged(f, g);
  const Json echo = gripper_json(g);
  std::vector<std::string> keys;
  for (const auto& [key, value] : echo.items()) keys.push_back(key);
  std::vector<std::string> names;
  for (const GripperField& f : gripper_fields()) names.push_back(f.name);
  EXPECT_EQ(keys, names);
  for (const GripperField& f : gripper_fields())
    EXPECT_EQ(echo[f.name], values_json(f, g)) << f.name;
  const GripperParams back = parse_gripper(echo);
  for (const GripperField& f : gripper_fields()) EXPECT_TRUE(same_values(f, back, g)) << f.name;
}

TEST(GripperFields, EveryValueOutOfItsRangeIsRefusedByName) {
  for (const GripperField& f : gripper_fields()) {
    for (int i = 0; i < f.count(); ++i) {
      const double beyond = std::isinf(f.hi) ? f.lo - 1 : f.hi * 2;
      for (double bad : {f.lo_closed ? f.lo - 1e-9 : f.lo, beyond, std::nan("")}) {
        GripperParams g;
        f.values(g)[i] = bad;
        SCOPED_TRACE(std::string(f.name) + "[" + std::to_string(i) + "] = " + std::to_string(bad));
        try {
          validate(g);
          ADD_FAILURE() << "accepted";
        } catch (const InputError& e) {
          EXPECT_EQ(std::string(e.what()),
                    std::string("gripper.") + f.name + ": " + f.range_text());
        }
      }
    }
  }
}

TEST(GripperFields, RangeMessagesAreTheOnesClientsKnow) {
  EXPECT_EQ(find_gripper_field("max_opening")->range_text(), "must be a length in (0, 2] m");
  EXPECT_EQ(find_gripper_field("min_opening")->range_text(), "must be a length ≥ 0 m");
  EXPECT_EQ(find_gripper_field("palm_size")->range_text(), "must be three lengths in (0, 2] m");
  EXPECT_EQ(find_gripper_field("closing_depth")->range_text(), "must be a depth in (0, 0.05] m");
  EXPECT_EQ(find_gripper_field("friction")->range_text(), "must be in (0, 5]");
  EXPECT_EQ(find_gripper_field("clearance")->range_text(), "must be in [0, 0.5] m");
  EXPECT_EQ(gripper_field_names(),
            "max_opening, min_opening, pad_width, pad_length, finger_thickness, finger_length, "
            "palm_size, "
            "closing_depth, friction, pregrasp_distance, clearance, max_grip_force");
  try {
    parse_gripper(Json{{"closing_dept", 0.002}});
    ADD_FAILURE() << "a misspelt field was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "gripper.closing_dept: unknown field (known: " + gripper_field_names() + ")");
  }
}

// A memoised answer told apart from a recomputation: a copy of the context shares its
// memo, and with an empty segmentation it has no candidate, so a plan that is not
// answered from the memo returns no grasp at all.
TEST(GripperFields, EveryFieldChangesThePlanMemoKey) {
  const Mesh mesh = make_hourglass(0.02, 0.03, 0.05, 0.5);
  const Segmentation s = segment(mesh, SegmentationOptions{});
  const PlanningContext context = make_planning_context(mesh, s);
  PlanOptions options;
  ASSERT_FALSE(plan(context, options).grasps.empty());
  const Segmentation nothing;
  PlanningContext emptied = context;
  emptied.segmentation = &nothing;
  ASSERT_FALSE(plan(emptied, options).grasps.empty())
      << "the memo did not answer the same question";
  for (const GripperField& f : gripper_fields()) {
    for (int i = 0; i < f.count(); ++i) {
      PlanOptions changed = options;
      double& v = f.values(changed.gripper)[i];
      v = v == 0 ? 0.001 : v * 1.01;
      EXPECT_TRUE(plan(emptied, changed).grasps.empty())
          << f.name << "[" << i << "] changed, and the memo answered with the old plan";
    }
  }
}

TEST(GripperFields, TheReadmeShowsEveryFieldWithItsDefault) {
  const std::string readme = read_source("README.md");
  const size_t section = readme.find("## The gripper JSON");
  ASSERT_NE(section, std::string::npos);
  const size_t open = readme.find("```json\n", section), close = readme.find("```", open + 8);
  ASSERT_NE(close, std::string::npos);
  const Json shown = Json::parse(readme.substr(open + 8, close - open - 8));
  EXPECT_EQ(shown, gripper_json(GripperParams{}));
}

TEST(GripperFields, TheOpenApiSchemasListEveryFieldWithItsDefault) {
  const Json doc = Json::parse(read_source("api/openapi.json"));
  const Json defaults = gripper_json(GripperParams{});
  for (const char* schema : {"Gripper", "GripperInput"}) {
    SCOPED_TRACE(schema);
    const Json& properties = doc["components"]["schemas"][schema]["properties"];
    ASSERT_EQ(properties.size(), gripper_fields().size());
    for (const GripperField& f : gripper_fields()) {
      ASSERT_TRUE(properties.contains(f.name)) << f.name;
      EXPECT_EQ(properties[f.name]["type"], f.count() == 1 ? "number" : "array") << f.name;
      const std::string description = properties[f.name]["description"];
      if (f.is_optional()) {  // no default: the description says what absence means
        EXPECT_NE(description.find("optional"), std::string::npos) << f.name;
        continue;
      }
      const size_t at = description.rfind("default ");
      ASSERT_NE(at, std::string::npos) << f.name;
      EXPECT_EQ(Json::parse(description.substr(at + 8)), defaults[f.name]) << f.name;
    }
  }
}

}  // namespace
}  // namespace quadgrasp::api
