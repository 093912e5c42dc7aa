// SRDF disabled-collision pairs (parsers/srdf.hpp): reading, every error path, and the round trip
// through write_srdf().
#include <initializer_list>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/parsers/srdf.hpp>

#include "support/mesh_files.hpp"

namespace {

const std::vector<std::string> kSrdfLinks{"base_link",    "shoulder_link", "upper_arm_link",
                                          "forearm_link", "wrist_1_link",  "a&b<\"c'>"};

const char* kSrdf = R"(<?xml version="1.0"?>
<robot name="ur5">
  <group name="manipulator"><chain base_link="base_link" tip_link="wrist_1_link"/></group>
  <virtual_joint name="fixed_base" type="fixed" parent_frame="world" child_link="base_link"/>
  <disable_collisions link1="base_link" link2="shoulder_link" reason="Adjacent"/>
  <disable_collisions link1="forearm_link" link2="upper_arm_link" reason="Adjacent"/>
  <end_effector name="ee" parent_link="wrist_1_link" group="manipulator"/>
  <disable_collisions link1="base_link" link2="wrist_1_link"/>
</robot>)";

void expect_srdf_error(const std::string& xml, std::initializer_list<std::string> needles) {
  try {
    vpc::read_srdf_disabled_pairs_string(xml, kSrdfLinks, "ur5.srdf");
    ADD_FAILURE() << "no vpc::ModelError for " << xml;
  } catch (const vpc::ModelError& e) {
    const std::string what = e.what();
    for (const std::string& n : needles) {
      EXPECT_NE(what.find(n), std::string::npos) << "'" << n << "' not in: " << what;
    }
  }
}

TEST(Srdf, ReadsThePairsAndIgnoresTheRest) {
  const auto pairs = vpc::read_srdf_disabled_pairs_string(kSrdf, kSrdfLinks);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0].link1, "base_link");
  EXPECT_EQ(pairs[0].link2, "shoulder_link");
  EXPECT_EQ(pairs[0].reason, "Adjacent");
  EXPECT_EQ(pairs[1].link1, "forearm_link");
  EXPECT_EQ(pairs[1].link2, "upper_arm_link");
  EXPECT_EQ(pairs[2].link2, "wrist_1_link");
  EXPECT_EQ(pairs[2].reason, "");  // no reason attribute
  EXPECT_TRUE(vpc::read_srdf_disabled_pairs_string("<robot name=\"r\"/>", kSrdfLinks).empty());
}

TEST(Srdf, FileAndItsErrors) {
  vpc::test::TempDir dir;
  vpc::test::write_text(dir.file("ur5.srdf"), kSrdf);
  EXPECT_EQ(vpc::read_srdf_disabled_pairs(dir.file("ur5.srdf"), kSrdfLinks).size(), 3u);
  try {
    vpc::read_srdf_disabled_pairs(dir.file("none.srdf"), kSrdfLinks);
    ADD_FAILURE() << "no error";
  } catch (const vpc::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("none.srdf': cannot open the file (no such file)"),
              std::string::npos)
        << e.what();
  }
}

TEST(Srdf, ErrorsNameTheSourceTheLineAndTheFix) {
  expect_srdf_error("<robot name=\"r\">\n\n<disable_collisions link1=\"a\"\n</robot>",
                    {"SRDF 'ur5.srdf', line 3", "does not parse"});
  expect_srdf_error("", {"does not parse"});
  expect_srdf_error("<srdf/>", {"root element is <srdf>", "expected <robot>"});
  expect_srdf_error("<robot>\n<disable_collisions link1=\"base_link\"/></robot>",
                    {"line 2: <disable_collisions> has no link2"});
  expect_srdf_error("<robot><disable_collisions link1=\"\" link2=\"base_link\"/></robot>",
                    {"has no link1"});
  expect_srdf_error(
      "<robot>\n\n\n<disable_collisions link1=\"base_link\" link2=\"forarm_link\"/></robot>",
      {"SRDF 'ur5.srdf', line 4: <disable_collisions> link2 = 'forarm_link' is not a link",
       "the 6 known links are 'base_link', 'shoulder_link', 'upper_arm_link', 'forearm_link', ...",
       "the nearest is 'forearm_link'"});
  try {
    vpc::read_srdf_disabled_pairs_string(
        "<robot><disable_collisions link1=\"a\" link2=\"b\"/></robot>", {});
    ADD_FAILURE() << "no error";
  } catch (const vpc::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("no link is known"), std::string::npos) << e.what();
  }
}

// The links of a URDF, in file order, are the known links of its SRDF; a broken URDF is named.
TEST(Srdf, UrdfLinkNamesAreTheKnownLinks) {
  const std::string urdf =
      "<robot name=\"r\">\n  <link name=\"base_link\"/>\n  <joint name=\"j\" type=\"fixed\">"
      "<parent link=\"base_link\"/><child link=\"tool\"/></joint>\n  <link name=\"tool\"/>\n"
      "</robot>";
  const std::vector<std::string> names = vpc::urdf_link_names_string(urdf, "r.urdf");
  EXPECT_EQ(names, (std::vector<std::string>{"base_link", "tool"}));
  EXPECT_EQ(vpc::read_srdf_disabled_pairs_string(
                "<robot><disable_collisions link1=\"tool\" link2=\"base_link\"/></robot>", names)
                .size(),
            1u);
  vpc::test::TempDir dir;
  vpc::test::write_text(dir.file("r.urdf"), urdf);
  EXPECT_EQ(vpc::urdf_link_names(dir.file("r.urdf")), names);
  const auto expect_error = [](const std::string& xml, const std::string& needle) {
    try {
      vpc::urdf_link_names_string(xml, "r.urdf");
      ADD_FAILURE() << "no error for " << xml;
    } catch (const vpc::ModelError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error("<robot name=\"r\">\n<link name=\"a\">\n</robot>",
               "URDF 'r.urdf', line 2: the XML does not parse");
  expect_error("<sdf/>", "URDF 'r.urdf': the root element is <sdf>; expected <robot>");
  expect_error("<robot>\n\n<link/></robot>", "URDF 'r.urdf', line 3: <link> has no name");
  EXPECT_THROW(vpc::urdf_link_names(dir.file("none.urdf")), vpc::ModelError);
}

TEST(Srdf, WriteThenReadGivesThePairsBack) {
  const std::vector<vpc::DisabledPair> pairs{{"base_link", "shoulder_link", "Adjacent"},
                                             {"forearm_link", "a&b<\"c'>", "Never & <never>"},
                                             {"wrist_1_link", "upper_arm_link", ""}};
  const std::string text = vpc::write_srdf("ur5 & co", pairs);
  EXPECT_NE(text.find("<disable_collisions link1=\"base_link\" link2=\"shoulder_link\" "
                      "reason=\"Adjacent\"/>"),
            std::string::npos)
      << text;
  const auto back = vpc::read_srdf_disabled_pairs_string(text, kSrdfLinks);
  ASSERT_EQ(back.size(), pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    EXPECT_EQ(back[i].link1, pairs[i].link1);
    EXPECT_EQ(back[i].link2, pairs[i].link2);
    EXPECT_EQ(back[i].reason, pairs[i].reason);
  }
  EXPECT_TRUE(vpc::read_srdf_disabled_pairs_string(vpc::write_srdf("r", {}), kSrdfLinks).empty());
}

TEST(Srdf, WriteRefusesWhatXmlCannotCarry) {
  EXPECT_THROW(vpc::write_srdf("", {}), vpc::InvalidArgument);
  EXPECT_THROW(vpc::write_srdf("r", {{"", "b", ""}}), vpc::InvalidArgument);
  try {
    vpc::write_srdf("r", {{"a", "b", "ok"}, {"a", "b\x01", "ok"}});
    ADD_FAILURE() << "no error";
  } catch (const vpc::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("pairs[1].link2"), std::string::npos) << e.what();
  }
}

}  // namespace
