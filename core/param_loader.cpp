// SPDX-License-Identifier: Apache-2.0
#include "core/param_loader.hpp"

#include <filesystem>
#include <fstream>
#include <map>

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

// yaml-cpp keeps the first of two equal keys in a mapping and ignores the second: an edit that
// "did nothing". Every mapping is checked, with both lines in the message.
bool check_duplicate_keys(const YAML::Node& node, const std::string& path, std::string& error) {
  if (node.IsMap()) {
    std::map<std::string, int> first_line;
    for (const auto& kv : node) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
      const auto [it, fresh] = first_line.emplace(key, kv.first.Mark().line + 1);
      if (!fresh) {
        error = path + ": line " + std::to_string(kv.first.Mark().line + 1) + ": key '" + key +
                "' appears twice in the same mapping (first on line " + std::to_string(it->second) + ")";
        return false;
      }
      if (!check_duplicate_keys(kv.second, path, error)) return false;
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) {
      if (!check_duplicate_keys(item, path, error)) return false;
    }
  }
  return true;
}

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

}  // namespace

bool is_utf8(std::string_view text) {
  const auto* p = reinterpret_cast<const unsigned char*>(text.data());
  const auto* end = p + text.size();
  while (p < end) {
    const unsigned char b = *p;
    size_t n = 0;                        // continuation bytes
    unsigned char lo = 0x80, hi = 0xBF;  // the first one's range
    if (b < 0x80) {
      ++p;
      continue;
    } else if (b >= 0xC2 && b <= 0xDF) {
      n = 1;
    } else if (b >= 0xE0 && b <= 0xEF) {
      n = 2;
      if (b == 0xE0) lo = 0xA0;  // overlong
      if (b == 0xED) hi = 0x9F;  // surrogates
    } else if (b >= 0xF0 && b <= 0xF4) {
      n = 3;
      if (b == 0xF0) lo = 0x90;  // overlong
      if (b == 0xF4) hi = 0x8F;  // above U+10FFFF
    } else {
      return false;
    }
    if (static_cast<size_t>(end - p) <= n || p[1] < lo || p[1] > hi) return false;
    for (size_t i = 2; i <= n; ++i) {
      if (p[i] < 0x80 || p[i] > 0xBF) return false;
    }
    p += n + 1;
  }
  return true;
}

bool apply_override(YAML::Node root, const std::string& assignment, ParamOrigins& origins, std::string& error) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    error = "--set " + assignment + ": expected key=value";
    return false;
  }
  // "k = 5" is k=5; a key with a space inside is no key.
  const std::string key = trimmed(assignment.substr(0, eq));
  const std::string text = trimmed(assignment.substr(eq + 1));
  if (key.find_first_of(" \t") != std::string::npos) {
    error = "--set " + assignment + ": a key has no spaces";
    return false;
  }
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
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    error = path + ": is a directory, expected a YAML file";
    return false;
  }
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
  } catch (const std::exception& e) {
    error = path + ": cannot read (" + e.what() + ")";
    return false;
  }
  if (!check_duplicate_keys(out, path, error)) return false;
  if (out.IsNull()) out = YAML::Node(YAML::NodeType::Map);
  if (!out.IsMap()) {
    error = path + ": expected a mapping at the top level";
    return false;
  }
  return true;
}

}  // namespace swiftlet
