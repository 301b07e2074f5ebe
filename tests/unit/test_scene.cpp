// Scenes (ensembles/scene.hpp): defaults merged key by key, defects named by rod and field,
// records that depend only on the rod (not on the number of threads), frames only when asked.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ensembles/scene.hpp"
#include "formats/problem_io.hpp"
#include "kirchhoff/errors.hpp"

namespace kirchhoff::ensembles {
namespace {

using nlohmann::json;

const char* const kDefaults = R"({
  "kind": "clamped-loaded",
  "rod": {"length": 2, "twist_ratio": 0.8},
  "left": {"position": [0, 0, 0], "d1": [0, 1, 0], "d2": [0, 0, 1]},
  "right": {"force": [0, 0, -1], "moment": [0, 0, 0]}})";

json scene_with(const json& rods, const json& output = json::object()) {
  return json{{"kind", "scene"}, {"defaults", json::parse(kDefaults)}, {"rods", rods}, {"output", output}};
}

std::string field_of(const json& document) {
  try {
    parse_scene(document);
  } catch (const InvalidInput& error) {
    return error.field();
  }
  return "(no error)";
}

TEST(Scene, MergeDefaultsKeyByKey) {
  const json defaults = json::parse(R"({"a": {"x": 1, "y": [1, 2]}, "b": 3, "c": {"z": 4}})");
  const json rod = json::parse(R"({"a": {"y": [5]}, "c": 7, "d": 8})");
  const json merged = merge_defaults(defaults, rod);
  EXPECT_EQ(merged, json::parse(R"({"a": {"x": 1, "y": [5]}, "b": 3, "c": 7, "d": 8})"));
  EXPECT_EQ(merge_defaults(json::object(), rod), rod);
}

TEST(Scene, RodsGetTheDefaults) {
  const Scene scene = parse_scene(scene_with(json::parse(R"([{}, {"rod": {"length": 3}}, {"left": {"position": [1, 2, 3]}}])"),
                                             {{"samples", 4}, {"frames", true}}));
  ASSERT_EQ(scene.rods.size(), 3u);
  EXPECT_EQ(scene.rods[0].rod.length.value, 2);
  EXPECT_EQ(scene.rods[1].rod.length.value, 3);
  EXPECT_EQ(scene.rods[1].rod.twist_ratio->value, 0.8);  // merged into the rod's own "rod"
  EXPECT_EQ(scene.rods[2].left.position[1].value, 2);
  EXPECT_EQ(scene.rods[2].left.d1[1].value, 1);  // left.d1 kept from the defaults
  EXPECT_EQ(scene.output.samples, 4);
  EXPECT_TRUE(scene.output.frames);
}

TEST(Scene, DefectsNameTheRodAndField) {
  EXPECT_EQ(field_of(scene_with(json::parse(R"([{}, {"rod": {"length": -1}}])"))), "rods[1].rod.length");
  EXPECT_EQ(field_of(scene_with(json::parse(R"([{"left": {"d2": [0, 1, 0]}}])"))), "rods[0].left.d2");
  EXPECT_EQ(field_of(scene_with(json::parse(R"([{"solver": {}}])"))), "rods[0].solver");
  EXPECT_EQ(field_of(scene_with(json::parse(R"([{"typo": 1}])"))), "rods[0].typo");
  EXPECT_EQ(field_of(scene_with(json::array())), "rods");
  EXPECT_EQ(field_of(scene_with(json::parse("[{}]"), {{"samples", 0}})), "output.samples");
  EXPECT_EQ(field_of(scene_with(json::parse("[{}]"), {{"frames", 1}})), "output.frames");
  json document = scene_with(json::parse("[{}]"));
  document["defaults"]["rod"]["length"] = 0;
  try {
    parse_scene(document);
    FAIL() << "a zero length from the defaults was accepted";
  } catch (const InvalidInput& error) {
    EXPECT_EQ(error.field(), "rods[0].rod.length");
    EXPECT_NE(std::string(error.what()).find("(from defaults)"), std::string::npos) << error.what();
  }
}

TEST(Scene, RecordsDoNotDependOnTheThreads) {
  const Scene scene = parse_scene(scene_with(
      json::parse(R"([{}, {"rod": {"length": 1.5}}, {"right": {"force": [0.3, 0, -1]}}, {"rod": {"length": 1}}])"),
      {{"samples", 6}}));
  RunnerOptions one, two;
  one.threads = 1, two.threads = 2;
  one.progress = two.progress = false;
  const SceneResult a = solve_scene(scene, one), b = solve_scene(scene, two);
  ASSERT_EQ(a.rods.size(), 4u);
  EXPECT_EQ(a.converged, 4);
  for (std::size_t i = 0; i < a.rods.size(); ++i) {
    EXPECT_EQ(a.rods[i].positions, b.rods[i].positions) << "rod " << i;
    EXPECT_EQ(a.rods[i].residual_norm, b.rods[i].residual_norm) << "rod " << i;
    ASSERT_EQ(a.rods[i].positions.size(), 3u * 7);
    EXPECT_TRUE(a.rods[i].frames.empty()) << "frames computed though not asked for";
    EXPECT_EQ(a.rods[i].positions[0], 0);  // from the clamp
    double length = 0;
    for (std::size_t k = 0; k + 1 < 7; ++k)
      length += std::hypot(a.rods[i].positions[3 * k + 3] - a.rods[i].positions[3 * k],
                           a.rods[i].positions[3 * k + 4] - a.rods[i].positions[3 * k + 1],
                           a.rods[i].positions[3 * k + 5] - a.rods[i].positions[3 * k + 2]);
    EXPECT_LE(length, a.rods[i].length * (1 + 1e-12));
    EXPECT_GT(length, a.rods[i].length * 0.98);
  }
}

TEST(Scene, FramesWhenAsked) {
  const Scene scene = parse_scene(scene_with(json::parse("[{}]"), {{"samples", 3}, {"frames", true}}));
  RunnerOptions options;
  options.progress = false;
  const SceneResult result = solve_scene(scene, options);
  ASSERT_EQ(result.rods.at(0).frames.size(), 9u * 4);
  // At the clamp: the file's d1, d2 and d3 = d1 x d2, to a few eps (the closed form's state at
  // s = 0 from its phase u0 and Euler angles: 1.4e-15 = 6.5 eps measured).
  const std::vector<double> clamp(result.rods[0].frames.begin(), result.rods[0].frames.begin() + 9);
  const std::vector<double> expected{0, 1, 0, 0, 0, 1, 1, 0, 0};
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(clamp[static_cast<std::size_t>(k)], expected[static_cast<std::size_t>(k)], 4e-15);
}

}  // namespace
}  // namespace kirchhoff::ensembles
