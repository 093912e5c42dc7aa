/// @file
/// @brief The definitions of <vpc/parsers/srdf.hpp>, which includes this file unless VPC_COMPILED
/// is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/parsers/srdf.hpp>

namespace vpc::detail {

VPC_INLINE std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0u : 1u)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

VPC_INLINE std::string known_links_text(const std::string& name,
                                        const std::vector<std::string>& known) {
  if (known.empty()) return "no link is known (the list of known links is empty)";
  std::string text = "the " + std::to_string(known.size()) + " known links are ";
  for (std::size_t i = 0; i < known.size() && i < 4; ++i) {
    text += (i > 0 ? ", '" : "'") + known[i] + "'";
  }
  if (known.size() > 4) text += ", ...";
  const auto nearest =
      std::min_element(known.begin(), known.end(), [&](const std::string& a, const std::string& b) {
        return edit_distance(name, a) < edit_distance(name, b);
      });
  return text + "; the nearest is '" + *nearest + "'";
}

VPC_INLINE const tinyxml2::XMLElement* parse_robot_xml(tinyxml2::XMLDocument& doc,
                                                       const std::string& xml,
                                                       const char* where,
                                                       const std::string& in,
                                                       const char* kind) {
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    const char* why = doc.ErrorStr();
    raise<ModelError>(where, in + ", line " + std::to_string(doc.ErrorLineNum()) +
                                 ": the XML does not parse (" +
                                 (why != nullptr ? why : "unknown reason") +
                                 "); expected a well-formed <robot> " + kind);
  }
  const tinyxml2::XMLElement* robot = doc.RootElement();
  if (robot == nullptr || std::string(robot->Name()) != "robot") {
    raise<ModelError>(where, in + ": the root element is " +
                                 (robot == nullptr ? std::string("missing")
                                                   : "<" + std::string(robot->Name()) + ">") +
                                 "; expected <robot>");
  }
  return robot;
}

}  // namespace vpc::detail

namespace vpc {

VPC_INLINE std::vector<DisabledPair> read_srdf_disabled_pairs_string(
    const std::string& xml,
    const std::vector<std::string>& known_links,
    const std::string& source_name) {
  const char* where = "srdf";
  const std::string in = "SRDF '" + source_name + "'";
  tinyxml2::XMLDocument doc;
  const tinyxml2::XMLElement* robot = detail::parse_robot_xml(doc, xml, where, in, "SRDF");
  std::vector<DisabledPair> pairs;
  for (const tinyxml2::XMLElement* e = robot->FirstChildElement("disable_collisions"); e != nullptr;
       e = e->NextSiblingElement("disable_collisions")) {
    const std::string at =
        in + ", line " + std::to_string(e->GetLineNum()) + ": <disable_collisions>";
    DisabledPair pair;
    for (const char* attribute : {"link1", "link2"}) {
      const char* value = e->Attribute(attribute);
      if (value == nullptr || *value == '\0') {
        detail::raise<ModelError>(where, at + " has no " + attribute +
                                             "; expected link1=\"...\" and link2=\"...\", two "
                                             "link names");
      }
      const std::string name = value;
      if (std::find(known_links.begin(), known_links.end(), name) == known_links.end()) {
        detail::raise<ModelError>(where, at + " " + attribute + " = '" + name +
                                             "' is not a link of the robot; expected a known link "
                                             "(" +
                                             detail::known_links_text(name, known_links) + ")");
      }
      (attribute[4] == '1' ? pair.link1 : pair.link2) = name;
    }
    const char* reason = e->Attribute("reason");
    pair.reason = reason != nullptr ? reason : "";
    pairs.push_back(std::move(pair));
  }
  return pairs;
}

VPC_INLINE std::vector<std::string> urdf_link_names_string(const std::string& xml,
                                                           const std::string& source_name) {
  const char* where = "urdf_link_names";
  const std::string in = "URDF '" + source_name + "'";
  tinyxml2::XMLDocument doc;
  const tinyxml2::XMLElement* robot = detail::parse_robot_xml(doc, xml, where, in, "URDF");
  std::vector<std::string> names;
  for (const tinyxml2::XMLElement* e = robot->FirstChildElement("link"); e != nullptr;
       e = e->NextSiblingElement("link")) {
    const char* name = e->Attribute("name");
    if (name == nullptr || *name == '\0') {
      detail::raise<ModelError>(where, in + ", line " + std::to_string(e->GetLineNum()) +
                                           ": <link> has no name; expected name=\"...\"");
    }
    names.emplace_back(name);
  }
  return names;
}

VPC_INLINE std::string write_srdf(const std::string& robot_name,
                                  const std::vector<DisabledPair>& pairs) {
  const char* where = "write_srdf";
  const auto check = [&](const std::string& what, const std::string& value, bool may_be_empty) {
    VPC_CHECK(may_be_empty || !value.empty(), where, what + " is empty; expected a name");
    for (const char c : value) {
      VPC_CHECK(static_cast<unsigned char>(c) >= 0x20, where,
                what + " = '" + value + "' holds a control character; expected printable text");
    }
  };
  check("robot_name", robot_name, false);
  tinyxml2::XMLDocument doc;
  doc.InsertEndChild(doc.NewDeclaration());
  tinyxml2::XMLElement* robot = doc.NewElement("robot");
  robot->SetAttribute("name", robot_name.c_str());
  doc.InsertEndChild(robot);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const DisabledPair& p = pairs[i];
    const std::string what = "pairs[" + std::to_string(i) + "]";
    check(what + ".link1", p.link1, false);
    check(what + ".link2", p.link2, false);
    check(what + ".reason", p.reason, true);
    tinyxml2::XMLElement* e = doc.NewElement("disable_collisions");
    e->SetAttribute("link1", p.link1.c_str());
    e->SetAttribute("link2", p.link2.c_str());
    e->SetAttribute("reason", p.reason.c_str());
    robot->InsertEndChild(e);
  }
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

}  // namespace vpc
