// SPDX-License-Identifier: Apache-2.0
#include "core/param_loader.hpp"

#include <fstream>

namespace swiftlet {

namespace {

// Recursion with by-value YAML::Node handles: yaml-cpp's Node::operator= re-points shared nodes,
// so walking down with one reassigned handle would corrupt the tree.
void set_path(YAML::Node node, const std::vector<std::string>& parts, size_t i, const YAML::Node& value) {
  if (i + 1 == parts.size()) {
    node[parts[i]] = value;
    return;
  }
  if (!node[parts[i]] || !node[parts[i]].IsMap()) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
  set_path(node[parts[i]], parts, i + 1, value);
}

}  // namespace

bool apply_override(YAML::Node root, const std::string& assignment, ParamOrigins& origins, std::string& error) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    error = "--set " + assignment + ": expected key=value";
    return false;
  }
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (parts.back().empty()) {
      error = "--set " + assignment + ": empty key component";
      return false;
    }
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    error = "--set " + assignment + ": value is not valid YAML (" + e.msg + ")";
    return false;
  }
  if (!root.IsMap()) {
    error = "--set " + assignment + ": configuration root is not a mapping";
    return false;
  }
  set_path(root, parts, 0, value);
  origins.overrides[key] = "--set " + assignment;
  return true;
}

bool load_yaml_file(const std::string& path, YAML::Node& out, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot open file";
    return false;
  }
  try {
    out = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    error = path + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg;
    return false;
  }
  if (out.IsNull()) out = YAML::Node(YAML::NodeType::Map);
  if (!out.IsMap()) {
    error = path + ": expected a mapping at the top level";
    return false;
  }
  return true;
}

}  // namespace swiftlet
