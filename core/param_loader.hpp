// SPDX-License-Identifier: Apache-2.0
// Loads Params structs (the visit() protocol of core/msg/params.hpp) from YAML, once, at start-up.
// Every error is collected with its origin (file or --set) and key path: unknown keys, wrong
// types and out-of-range values. Missing keys keep the struct's documented default.
#pragma once
#include <array>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <algorithm>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

namespace swiftlet {

// Where each key path came from, for error messages: "config/missions/hover.yaml" or "--set".
struct ParamOrigins {
  std::string file;
  std::map<std::string, std::string> overrides;  // key path -> origin text
  // The override that set `path` or any section containing it ("a.b[2]" -> "a.b" -> "a").
  std::string where(const std::string& path) const {
    std::string key = path.substr(0, path.find('['));
    while (!key.empty()) {
      const auto it = overrides.find(key);
      if (it != overrides.end()) return it->second;
      const auto dot = key.rfind('.');
      if (dot == std::string::npos) break;
      key.resize(dot);
    }
    return file;
  }
};

// Whether `text` is well-formed UTF-8 (the Unicode Standard's Table 3-7: no overlong forms, no
// surrogates, nothing above U+10FFFF).
bool is_utf8(std::string_view text);

// What a Params struct's valid() hook reports to: report(key, what), key relative to the struct.
using ParamReport = std::function<void(const std::string& key, const std::string& what)>;

class YamlParamReader {
 public:
  YamlParamReader(YAML::Node node, std::string prefix, const ParamOrigins& origins,
                  std::vector<std::string>& errors)
      : node_(std::move(node)), prefix_(std::move(prefix)), origins_(origins), errors_(errors) {
    if (node_ && !node_.IsNull() && !node_.IsMap()) {
      error(prefix_.empty() ? "(top level)" : prefix_.substr(0, prefix_.size() - 1), "expected a mapping");
      node_ = YAML::Node();
    }
  }

  template <class T>
  void num(const char* key, T& member, double lo, double hi, const char* /*doc*/) {
    known_.insert(key);
    const YAML::Node v = lookup(key);
    if (!v) return;
    const std::string path = prefix_ + key;
    if constexpr (std::is_same_v<T, double> || std::is_same_v<T, int>) {
      read_scalar(v, path, member, lo, hi);
    } else if constexpr (is_std_array<T>::value) {
      read_vector(v, path, member.data(), static_cast<int>(member.size()), lo, hi);
    } else {
      static_assert(T::ColsAtCompileTime == 1 && T::RowsAtCompileTime > 0, "fixed-size column vector");
      read_vector(v, path, member.data(), static_cast<int>(T::RowsAtCompileTime), lo, hi);
    }
  }

  void flag(const char* key, bool& member, const char* /*doc*/) {
    known_.insert(key);
    const YAML::Node v = lookup(key);
    if (!v) return;
    bool out = false;
    if (!v.IsScalar() || !YAML::convert<bool>::decode(v, out)) {
      error(prefix_ + key, "expected true or false, got " + show(v));
      return;
    }
    member = out;
  }

  void text(const char* key, std::string& member, const char* /*doc*/) {
    known_.insert(key);
    const YAML::Node v = lookup(key);
    if (!v) return;
    if (!v.IsScalar()) {
      error(prefix_ + key, "expected a string, got " + show(v));
      return;
    }
    // YAML is Unicode; yaml-cpp passes other bytes through, and the run's JSON (the recording's
    // /config, summary.json) could not hold them.
    if (!is_utf8(v.Scalar())) {
      error(prefix_ + key, "expected UTF-8 text, got bytes that are not");
      return;
    }
    member = v.Scalar();
  }

  // One of a fixed set of words; `choices` lists them for the message.
  template <class E>
  void choice(const char* key, E& member, std::initializer_list<std::pair<const char*, E>> choices,
              const char* /*doc*/) {
    known_.insert(key);
    const YAML::Node v = lookup(key);
    if (!v) return;
    std::string list;
    for (const auto& [name, value] : choices) {
      if (v.IsScalar() && v.Scalar() == name) {
        member = value;
        return;
      }
      list += list.empty() ? name : std::string("|") + name;
    }
    error(prefix_ + key, "expected one of " + list + ", got " + show(v));
  }

  template <class P>
  void section(const char* key, P& sub) {
    known_.insert(key);
    YamlParamReader child(lookup(key), prefix_ + key + ".", origins_, errors_);
    sub.visit(child);
    child.finish();
    child.check(sub);
  }

  // The cross-check hook of the Params protocol: a struct with `void valid(R& report) const`
  // reports values that pass each range but not together, as report("key", "what").
  template <class P>
  void check(const P& params) {
    if constexpr (requires(ParamReport& r) { params.valid(r); }) {
      ParamReport report = [this](const std::string& key, const std::string& what) { error(prefix_ + key, what); };
      params.valid(report);
    }
  }

  // Reports keys present in the YAML that the struct did not ask for.
  void finish() {
    if (!node_ || !node_.IsMap()) return;
    for (const auto& kv : node_) {
      const std::string key = kv.first.Scalar();
      if (known_.count(key) == 0) {
        std::string list;
        for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
        error(prefix_ + key, "unknown key (known here: " + list + ")");
      }
    }
  }

 private:
  template <class T>
  struct is_std_array : std::false_type {};
  template <class U, size_t N>
  struct is_std_array<std::array<U, N>> : std::true_type {};

  YAML::Node lookup(const char* key) const {
    if (!node_ || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& const_node = node_;
    return const_node[key];
  }

  static std::string show(const YAML::Node& v) {
    if (v.IsScalar()) return "'" + v.Scalar() + "'";
    if (v.IsSequence()) return "a list";
    if (v.IsMap()) return "a mapping";
    return "nothing";
  }

  template <class T>
  void read_scalar(const YAML::Node& v, const std::string& path, T& member, double lo, double hi) {
    T out{};
    if (!v.IsScalar() || !YAML::convert<T>::decode(v, out)) {
      error(path, std::string("expected ") + (std::is_same_v<T, int> ? "an integer" : "a number") +
                      " in " + range(lo, hi) + ", got " + show(v));
      return;
    }
    if (!(static_cast<double>(out) >= lo && static_cast<double>(out) <= hi)) {
      error(path, "expected a value in " + range(lo, hi) + ", got " + v.Scalar());
      return;
    }
    member = out;
  }

  void read_vector(const YAML::Node& v, const std::string& path, double* data, int n, double lo, double hi) {
    if (!v.IsSequence() || static_cast<int>(v.size()) != n) {
      error(path, "expected a list of " + std::to_string(n) + " numbers in " + range(lo, hi) + ", got " + show(v) +
                      (v.IsSequence() ? " of " + std::to_string(v.size()) : ""));
      return;
    }
    // Validate every element before writing any, so a bad list leaves the default intact.
    std::vector<double> tmp(static_cast<size_t>(n));
    for (size_t i = 0; i < tmp.size(); ++i) {
      if (!v[i].IsScalar() || !YAML::convert<double>::decode(v[i], tmp[i]) || !(tmp[i] >= lo && tmp[i] <= hi)) {
        error(path + "[" + std::to_string(i) + "]", "expected a number in " + range(lo, hi) + ", got " + show(v[i]));
        return;
      }
    }
    std::copy(tmp.begin(), tmp.end(), data);
  }

  static std::string range(double lo, double hi) {
    std::ostringstream s;
    s << "[" << lo << ", " << hi << "]";
    return s.str();
  }

  void error(const std::string& path, const std::string& what) {
    errors_.push_back(origins_.where(path) + ": key '" + path + "': " + what);
  }

  YAML::Node node_;
  std::string prefix_;
  const ParamOrigins& origins_;
  std::vector<std::string>& errors_;
  std::set<std::string> known_;
};

// Reads `params` from `root`; appends errors (empty = success).
template <class P>
void read_params(const YAML::Node& root, const ParamOrigins& origins, P& params, std::vector<std::string>& errors,
                 const std::string& prefix = "") {
  YamlParamReader reader(root, prefix, origins, errors);
  params.visit(reader);
  reader.finish();
  reader.check(params);
}

// Applies one `key.path=value` override (value parsed as YAML) into `root`, recording its origin.
// Returns false with a message when the text is not of the form key=value.
bool apply_override(YAML::Node root, const std::string& assignment, ParamOrigins& origins, std::string& error);

// Loads a YAML file; on failure returns false with "FILE: line L: what" in `error`.
bool load_yaml_file(const std::string& path, YAML::Node& out, std::string& error);

// Writes every parameter as "path = value" lines (for the log header and summary).
class ParamPrinter {
 public:
  explicit ParamPrinter(std::string prefix = "") : prefix_(std::move(prefix)) {}
  template <class T>
  void num(const char* key, const T& member, double, double, const char*) {
    std::ostringstream s;
    s.precision(10);
    if constexpr (std::is_arithmetic_v<T>) {
      s << member;
    } else {
      s << "[";
      for (int i = 0; i < static_cast<int>(std::size(member)); ++i) s << (i ? ", " : "") << member[i];
      s << "]";
    }
    lines_.push_back(prefix_ + key + " = " + s.str());
  }
  void flag(const char* key, const bool& member, const char*) {
    lines_.push_back(prefix_ + key + " = " + (member ? "true" : "false"));
  }
  void text(const char* key, const std::string& member, const char*) { lines_.push_back(prefix_ + key + " = " + member); }
  template <class E>
  void choice(const char* key, const E& member, std::initializer_list<std::pair<const char*, E>> choices, const char*) {
    for (const auto& [name, value] : choices) {
      if (value == member) lines_.push_back(prefix_ + key + " = " + name);
    }
  }
  template <class P>
  void section(const char* key, P& sub) {
    ParamPrinter child(prefix_ + key + ".");
    sub.visit(child);
    lines_.insert(lines_.end(), child.lines_.begin(), child.lines_.end());
  }
  const std::vector<std::string>& lines() const { return lines_; }

 private:
  std::string prefix_;
  std::vector<std::string> lines_;
};

// Writes every parameter into a JSON object (exact doubles). JSON is YAML, so a dump of it reads
// back through read_params() unchanged: this is how a recording carries its configuration.
class ParamJsonWriter {
 public:
  explicit ParamJsonWriter(nlohmann::json& out) : out_(out) { out_ = nlohmann::json::object(); }
  template <class T>
  void num(const char* key, const T& member, double, double, const char*) {
    if constexpr (std::is_arithmetic_v<T>) {
      out_[key] = member;
    } else {
      nlohmann::json list = nlohmann::json::array();
      for (int i = 0; i < static_cast<int>(std::size(member)); ++i) list.push_back(member[i]);
      out_[key] = list;
    }
  }
  void flag(const char* key, const bool& member, const char*) { out_[key] = member; }
  void text(const char* key, const std::string& member, const char*) { out_[key] = member; }
  template <class E>
  void choice(const char* key, const E& member, std::initializer_list<std::pair<const char*, E>> choices, const char*) {
    for (const auto& [name, value] : choices) {
      if (value == member) out_[key] = name;
    }
  }
  template <class P>
  void section(const char* key, P& sub) {
    ParamJsonWriter child(out_[key]);
    sub.visit(child);
  }

 private:
  nlohmann::json& out_;
};

// Every parameter with its value, range and doc (for `swiftlet params`): one JSON object per
// key, {"key", "value", "min", "max", "choices", "doc", "unit"}.
class ParamLister {
 public:
  explicit ParamLister(std::vector<nlohmann::ordered_json>& out, std::string prefix = "")
      : out_(out), prefix_(std::move(prefix)) {}
  template <class T>
  void num(const char* key, const T& member, double lo, double hi, const char* doc) {
    nlohmann::ordered_json value;
    if constexpr (std::is_arithmetic_v<T>) {
      value = member;
    } else {
      value = nlohmann::ordered_json::array();
      for (int i = 0; i < static_cast<int>(std::size(member)); ++i) value.push_back(member[i]);
    }
    add(key, std::move(value), doc, {{"min", lo}, {"max", hi}});
  }
  void flag(const char* key, const bool& member, const char* doc) { add(key, member, doc, {}); }
  void text(const char* key, const std::string& member, const char* doc) { add(key, member, doc, {}); }
  template <class E>
  void choice(const char* key, const E& member, std::initializer_list<std::pair<const char*, E>> choices, const char* doc) {
    nlohmann::ordered_json names = nlohmann::ordered_json::array();
    std::string current;
    for (const auto& [name, value] : choices) {
      names.push_back(name);
      if (value == member) current = name;
    }
    add(key, current, doc, {{"choices", names}});
  }
  template <class P>
  void section(const char* key, P& sub) {
    ParamLister child(out_, prefix_ + key + ".");
    sub.visit(child);
  }
  // The unit of a parameter as its doc ends (", m/s") — the convention of every Params struct.
  static std::string unit_of(const std::string& doc) {
    const auto comma = doc.rfind(", ");
    if (comma == std::string::npos || doc.size() - comma - 2 > 16) return "";
    return doc.substr(comma + 2);
  }

 private:
  void add(const char* key, nlohmann::ordered_json value, const char* doc, nlohmann::ordered_json extra) {
    nlohmann::ordered_json e{{"key", prefix_ + key}, {"value", std::move(value)}};
    for (auto& [k, v] : extra.items()) e[k] = v;
    e["doc"] = doc;
    e["unit"] = unit_of(doc);
    out_.push_back(std::move(e));
  }
  std::vector<nlohmann::ordered_json>& out_;
  std::string prefix_;
};

template <class P>
std::vector<nlohmann::ordered_json> list_params(P& params) {
  std::vector<nlohmann::ordered_json> out;
  ParamLister lister(out);
  params.visit(lister);
  return out;
}

template <class P>
nlohmann::json params_to_json(P& params) {
  nlohmann::json j;
  ParamJsonWriter writer(j);
  params.visit(writer);
  return j;
}

template <class P>
std::vector<std::string> print_params(P& params) {
  ParamPrinter printer;
  params.visit(printer);
  return printer.lines();
}

}  // namespace swiftlet
