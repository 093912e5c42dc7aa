/// @file
/// @brief The definitions of <vpc/parsers/collada_check.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/parsers/collada_check.hpp>

namespace vpc::detail {

VPC_INLINE void check_collada(const std::string& bytes, const std::string& in) {
  const char* where = "read_mesh_file";
  tinyxml2::XMLDocument doc;
  if (doc.Parse(bytes.data(), bytes.size()) != tinyxml2::XML_SUCCESS) {
    raise<ModelError>(where, in + ", line " + std::to_string(doc.ErrorLineNum()) +
                                 ": not well-formed XML (" + doc.ErrorStr() +
                                 "); expected a COLLADA file");
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (root == nullptr || std::strcmp(root->Name(), "COLLADA") != 0) {
    raise<ModelError>(where, in + ": the root element is not <COLLADA>; expected a COLLADA file");
  }
  const std::size_t limit = bytes.size();
  const auto at = [&](const tinyxml2::XMLElement* e) {
    return in + ", line " + std::to_string(e->GetLineNum()) + ", <" + e->Name() + ">";
  };
  // A whole number up to the file's size (and no more digits than that needs).
  const auto small_whole = [&](const char* s, std::size_t n) {
    if (n == 0 || n > 12) return false;
    std::size_t value = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (s[i] < '0' || s[i] > '9') return false;
      value = value * 10 + static_cast<std::size_t>(s[i] - '0');
    }
    return value <= limit;
  };
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  const auto is_one_of = [](const char* name, std::initializer_list<const char*> names) {
    for (const char* n : names) {
      if (std::strcmp(name, n) == 0) return true;
    }
    return false;
  };

  std::unordered_map<std::string, const tinyxml2::XMLElement*> node_by_id;
  std::vector<const tinyxml2::XMLElement*> nodes;
  std::vector<const tinyxml2::XMLElement*> stack{root};
  while (!stack.empty()) {
    const tinyxml2::XMLElement* e = stack.back();
    stack.pop_back();
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a != nullptr; a = a->Next()) {
      if (!is_one_of(a->Name(), {"count", "stride", "offset", "set"})) continue;
      if (!small_whole(a->Value(), std::strlen(a->Value()))) {
        raise<ModelError>(where, at(e) + ": " + a->Name() + " = '" + a->Value() +
                                     "'; expected a whole number of at most the file's size (" +
                                     std::to_string(limit) + ")");
      }
    }
    const bool indices = is_one_of(e->Name(), {"p", "vcount", "v", "h", "int_array"});
    const bool reals = is_one_of(
        e->Name(), {"float_array", "matrix", "translate", "rotate", "scale", "lookat", "skew"});
    if (indices || reals) {
      for (const tinyxml2::XMLNode* t = e->FirstChild(); t != nullptr; t = t->NextSibling()) {
        if (t->ToText() == nullptr) continue;
        const char* s = t->Value();
        for (std::size_t i = 0; s[i] != '\0';) {
          if (is_space(s[i])) {
            ++i;
            continue;
          }
          std::size_t j = i;
          while (s[j] != '\0' && !is_space(s[j])) ++j;
          bool ok = true;
          if (indices) {
            // int_array holds any integers; a skin's <v> uses -1 for the bind shape.
            const bool negative = s[i] == '-' && is_one_of(e->Name(), {"int_array", "v"});
            ok = small_whole(s + i + (negative ? 1 : 0), j - i - (negative ? 1 : 0));
          } else {
            for (std::size_t k = i; k < j && ok; ++k) ok = std::strchr("0123456789+-.eE", s[k]);
          }
          if (!ok) {
            raise<ModelError>(where, at(e) + ": '" +
                                         std::string(s + i, std::min<std::size_t>(j - i, 40)) +
                                         "' is not " +
                                         (indices ? "an index (a whole number of at most the "
                                                    "file's size)"
                                                  : "a number") +
                                         "; expected a list of numbers");
          }
          i = j;
        }
      }
    }
    if (std::strcmp(e->Name(), "node") == 0) {
      nodes.push_back(e);
      const char* id = e->Attribute("id");
      if (id != nullptr) node_by_id.emplace(id, e);
    }
    for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c != nullptr;
         c = c->NextSiblingElement()) {
      stack.push_back(c);
    }
  }

  // Node expansion: a node counts itself, its child nodes and the nodes it instantiates (with
  // theirs). Depth first, with colours to find a cycle; sizes saturate above the bound.
  std::unordered_map<const tinyxml2::XMLElement*, std::size_t> size;  // absent: not visited
  std::unordered_map<const tinyxml2::XMLElement*, bool> open;
  const auto targets = [&](const tinyxml2::XMLElement* n) {
    std::vector<const tinyxml2::XMLElement*> out;
    for (const tinyxml2::XMLElement* c = n->FirstChildElement(); c != nullptr;
         c = c->NextSiblingElement()) {
      if (std::strcmp(c->Name(), "node") == 0) out.push_back(c);
      if (std::strcmp(c->Name(), "instance_node") != 0) continue;
      const char* url = c->Attribute("url");
      if (url == nullptr || url[0] != '#') continue;
      const auto it = node_by_id.find(url + 1);
      if (it != node_by_id.end()) out.push_back(it->second);
    }
    return out;
  };
  for (const tinyxml2::XMLElement* start : nodes) {
    if (size.count(start) > 0) continue;
    std::vector<std::pair<const tinyxml2::XMLElement*, bool>> dfs{{start, false}};
    while (!dfs.empty()) {
      const auto [n, done] = dfs.back();
      dfs.pop_back();
      if (done) {
        std::size_t total = 1;
        for (const tinyxml2::XMLElement* t : targets(n)) {
          total = std::min(total + size[t], kMaxColladaNodes + 1);
        }
        size[n] = total;
        open[n] = false;
        if (total > kMaxColladaNodes) {
          raise<ModelError>(where, at(n) + ": its node instances expand to more than " +
                                       std::to_string(kMaxColladaNodes) +
                                       " nodes; expected at most that many");
        }
        continue;
      }
      if (size.count(n) > 0) continue;
      if (open[n]) {
        raise<ModelError>(where, at(n) +
                                     ": it instantiates itself (through <instance_node> or "
                                     "a child node); expected a tree of nodes");
      }
      open[n] = true;
      dfs.emplace_back(n, true);
      for (const tinyxml2::XMLElement* t : targets(n)) {
        if (open[t] && size.count(t) == 0) {
          raise<ModelError>(where, at(t) +
                                       ": it instantiates itself (through <instance_node> "
                                       "or a child node); expected a tree of nodes");
        }
        if (size.count(t) == 0) dfs.emplace_back(t, false);
      }
    }
  }
}

}  // namespace vpc::detail
