#include "scenario_clearances.hpp"

#include <string>

#include "expression.hpp"
#include "yaml_reader.hpp"

namespace vpc::app::detail {

namespace {

/// The side `{arm, link}` of node `n` at path `p`: the arm's index (-1: any), the link ("": any).
LinkMatch read_side(const Reader& r,
                    const YAML::Node& n,
                    const std::string& p,
                    const Scenario& sc) {
  LinkMatch m;
  if (n["arm"].IsDefined()) {
    const std::string ap = child_path(p, "arm");
    const std::string name = r.string(n["arm"], ap);
    std::vector<std::string> names;
    for (std::size_t a = 0; a < sc.arms.size(); ++a) {
      if (sc.arms[a].name == name) m.arm = static_cast<Index>(a);
      names.push_back(sc.arms[a].name);
    }
    if (m.arm < 0) {
      std::string list;
      for (const std::string& s : names) list += (list.empty() ? "" : ", ") + s;
      r.fail(ap, n["arm"],
             "unknown arm " + quote_text(name) + "; the arms are " + list + "; did you mean '" +
                 nearest_word(name, names) + "'?");
    }
  }
  if (n["link"].IsDefined()) {
    const std::string lp = child_path(p, "link");
    m.link = r.string(n["link"], lp);
    if (m.link.empty()) r.fail(lp, n["link"], "empty link name; leave the key out for any link");
  }
  return m;
}

}  // namespace

std::vector<PairRule> read_clearances(const Reader& r, const YAML::Node& top, const Scenario& sc) {
  std::vector<PairRule> rules;
  const YAML::Node list = top["clearances"];
  if (!list.IsDefined() || list.IsNull()) return rules;
  if (!list.IsSequence()) {
    r.fail("clearances", list,
           std::string("expected a list of clearances, got ") + node_kind(list));
  }
  if (list.size() > kMaxClearances) {
    r.fail("clearances", list,
           std::to_string(list.size()) + " clearances; a scenario has at most " +
               std::to_string(kMaxClearances));
  }
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string p = index_path("clearances", k);
    const YAML::Node n = list[k];
    r.check_map(n, p, keys_of("clearances[]"));
    PairRule rule;
    rule.a = read_side(r, n, p, sc);
    const bool with = n["with"].IsDefined(), obstacle = n["obstacle"].IsDefined();
    if (with == obstacle) {
      r.fail(p, n,
             with ? "give either 'with' (the other link) or 'obstacle', not both"
                  : "missing key; expected 'with: {arm, link}' (the other link) or 'obstacle' "
                    "(an obstacle's name, or \"*\" for any)");
    }
    if (with) {
      const std::string wp = child_path(p, "with");
      r.check_map(n["with"], wp, keys_of("clearances[].with"));
      rule.b = read_side(r, n["with"], wp, sc);
    } else {
      rule.obstacle = r.string(n["obstacle"], child_path(p, "obstacle"));
      if (rule.obstacle.empty()) {
        r.fail(child_path(p, "obstacle"), n["obstacle"],
               "empty obstacle name; expected an obstacle's name, or \"*\" for any");
      }
    }
    const bool d_min = n["d_min"].IsDefined(), exclude = n["exclude"].IsDefined();
    if (d_min == exclude) {
      r.fail(p, n,
             d_min ? "give either 'd_min' or 'exclude', not both"
                   : "missing key; expected 'd_min' (the pairs' clearance, m) or 'exclude: true' "
                     "(leave the pairs out)");
    }
    if (d_min) {
      rule.d_min = r.number_in(n["d_min"], child_path(p, "d_min"), is_non_negative, ">= 0 m");
    } else if (!r.boolean(n["exclude"], child_path(p, "exclude"))) {
      r.fail(child_path(p, "exclude"), n["exclude"],
             "exclude: false leaves the rule without effect; write exclude: true to leave the "
             "pairs out, or d_min for their clearance");
    }
    rules.push_back(std::move(rule));
  }
  return rules;
}

}  // namespace vpc::app::detail
