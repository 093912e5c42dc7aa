// Tests of the `clearances` list of a scenario (apps/scenario/scenario_clearances.hpp): each entry is a
// vpc::PairRule of the controller's options, the arms by index; scenario.json gives them by arm
// name; every error names the entry, and a link or an obstacle the distance set does not have is
// refused while the scenario is read. The collision models of the paper's files.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scenario_files.hpp"

namespace {

using namespace vpc_scenario_test;  // NOLINT: the shared helpers and fixture

class ScenarioClearances : public ScenarioFiles {
 protected:
  /// The base file (two PR2 arms, the URDF's capsules), an obstacle named `post`, and `rules`.
  static std::string with_rules(const std::string& rules) {
    return base_yaml() +
           "obstacles:\n  - {name: post, sphere: {center: [0.8, 0, -0.3], radius: 0.05}}\n"
           "clearances:\n" +
           rules;
  }
};

TEST_F(ScenarioClearances, ClearancesAreThePairRules) {
  const Scenario sc = load_scenario(write(with_rules(
      "  - {arm: right, link: r_forearm_link, with: {arm: left, link: l_forearm_link}, "
      "d_min: 0.05}\n"
      "  - {obstacle: post, d_min: 0.2}\n"
      "  - {arm: left, obstacle: \"*\", exclude: true}\n"
      "  - {arm: right, link: r_forearm_link, with: {link: r_upper_arm_link}, exclude: yes}\n")));
  const std::vector<vpc::PairRule>& rules = sc.controller.clearances;
  ASSERT_EQ(rules.size(), 4u);
  EXPECT_EQ(rules[0].a.arm, 0);
  EXPECT_EQ(rules[0].a.link, "r_forearm_link");
  EXPECT_EQ(rules[0].b.arm, 1);
  EXPECT_EQ(rules[0].b.link, "l_forearm_link");
  EXPECT_EQ(rules[0].obstacle, "");
  ASSERT_TRUE(rules[0].d_min.has_value());
  EXPECT_DOUBLE_EQ(*rules[0].d_min, 0.05);
  EXPECT_EQ(rules[1].a.arm, -1);  // any arm, any link
  EXPECT_EQ(rules[1].obstacle, "post");
  EXPECT_DOUBLE_EQ(*rules[1].d_min, 0.2);
  EXPECT_EQ(rules[2].a.arm, 1);
  EXPECT_EQ(rules[2].a.link, "");
  EXPECT_EQ(rules[2].obstacle, "*");
  EXPECT_FALSE(rules[2].d_min.has_value());
  EXPECT_EQ(rules[3].b.arm, -1);
  EXPECT_FALSE(rules[3].d_min.has_value());
  // The distance set takes them: the last matching rule leaves the left arm no obstacle pair.
  const vpc::app::ControllerSize with = vpc::app::controller_size(sc);
  Scenario none = sc;
  none.controller.clearances.clear();
  EXPECT_LT(with.distances, vpc::app::controller_size(none).distances);
  const std::string json = vpc::app::to_json(sc);
  for (const char* key :
       {"{\"arm\": \"right\", \"link\": \"r_forearm_link\", \"with\": {\"arm\": \"left\", "
        "\"link\": \"l_forearm_link\"}, \"d_min\": 0.05}",
        "{\"arm\": \"left\", \"link\": null, \"obstacle\": \"*\", \"exclude\": true}",
        "{\"arm\": null, \"link\": null, \"obstacle\": \"post\", \"d_min\": 0.2}"}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
  }
}

TEST_F(ScenarioClearances, BadClearancesAreNamed) {
  const std::string ok = "with: {arm: left}, d_min: 0.05}\n";
  expect_error(with_rules("  - {arm: rihgt, " + ok), "clearances[0].arm",
               "unknown arm 'rihgt'; the arms are right, left; did you mean 'right'?");
  expect_error(with_rules("  - {arm: right, with: {arm: lft}, d_min: 0.05}\n"),
               "clearances[0].with.arm", "did you mean 'left'?");
  expect_error(with_rules("  - {obstacle: post, exclude: true}\n  - {arm: right, dmin: 0.1}\n"),
               "clearances[1].dmin", "unknown key; did you mean 'd_min'?");
  expect_error(with_rules("  - {arm: right, with: {arm: left, lnk: x}, d_min: 0.05}\n"),
               "clearances[0].with.lnk", "did you mean 'link'?");
  expect_error(with_rules("  - {arm: right, obstacle: post, " + ok), "clearances[0]",
               "give either 'with' (the other link) or 'obstacle', not both");
  expect_error(with_rules("  - {arm: right, d_min: 0.05}\n"), "clearances[0]",
               "missing key; expected 'with: {arm, link}' (the other link) or 'obstacle'");
  expect_error(with_rules("  - {arm: right, obstacle: post, d_min: 0.1, exclude: true}\n"),
               "clearances[0]", "give either 'd_min' or 'exclude', not both");
  expect_error(with_rules("  - {arm: right, obstacle: post}\n"), "clearances[0]",
               "missing key; expected 'd_min' (the pairs' clearance, m) or 'exclude: true'");
  expect_error(with_rules("  - {arm: right, obstacle: post, d_min: -0.1}\n"), "clearances[0].d_min",
               "value -0.1 is out of range; expected >= 0 m");
  expect_error(with_rules("  - {arm: right, obstacle: post, exclude: false}\n"),
               "clearances[0].exclude", "exclude: false leaves the rule without effect");
  expect_error(with_rules("  - {arm: right, link: \"\", obstacle: post, exclude: true}\n"),
               "clearances[0].link", "empty link name");
  expect_error(base_yaml() + "clearances: {arm: right}\n", "clearances",
               "expected a list of clearances, got a mapping");
  // Names the distance set does not have: refused while reading, with the library's reason.
  expect_error(with_rules("  - {obstacle: post, exclude: true}\n"
                          "  - {arm: right, link: r_forarm_link, obstacle: post, d_min: 0.1}\n"),
               "clearances[1]",
               "no arm 1 has a link 'r_forarm_link' with collision geometry; expected a URDF "
               "link name of the arm's chain");
  expect_error(with_rules("  - {arm: left, link: r_forearm_link, obstacle: post, d_min: 0.1}\n"),
               "clearances[0]", "no arm 2 has a link 'r_forearm_link'");
  expect_error(with_rules("  - {arm: right, obstacle: tree, exclude: true}\n"), "clearances[0]",
               "no obstacle is named 'tree'; expected the name of an obstacle, or \"*\" for any");
}

// The paper's files keep the paper's segments (the figures), with the PR2's shapes read; the
// collision model and self-collision keys reach the options.
TEST_F(ScenarioClearances, CollisionModelKeysAreRead) {
  for (const std::string& file : paper_files()) {
    const Scenario sc = load_scenario(scenario_path(file));
    EXPECT_EQ(sc.controller.collision_model, vpc::CollisionModel::PaperSegments) << file;
    EXPECT_NE(vpc::app::to_json(sc).find("\"collision_model\": \"paper_segments\""),
              std::string::npos)
        << file;
    std::size_t shapes = 0;
    for (const vpc::LinkCollision& l : sc.arms[0].model->chain().links) shapes += l.shapes.size();
    EXPECT_GT(shapes, 0u) << file;
  }
  const Scenario sc = load_scenario(
      write(edited("  dt: 0.05\n",
                   "  dt: 0.05\n  collision_model: capsules\n  self_collision: false\n"
                   "  self_d_min: 0.03\n")));
  EXPECT_EQ(sc.controller.collision_model, vpc::CollisionModel::Capsules);
  EXPECT_FALSE(sc.controller.self_collision);
  EXPECT_DOUBLE_EQ(sc.controller.self_d_min, 0.03);
  expect_error(edited("  dt: 0.05\n", "  dt: 0.05\n  collision_model: segments\n"),
               "controller.collision_model", "did you mean 'paper_segments'?");
  expect_error(edited("  dt: 0.05\n", "  dt: 0.05\n  self_d_min: -1\n"), "controller.self_d_min",
               "expected >= 0 m");
}

}  // namespace
