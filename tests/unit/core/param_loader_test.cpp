// SPDX-License-Identifier: Apache-2.0
// Param loader (core/msg/params.hpp protocol): defaults, reading every kind of field, and the
// error contract of DESIGN §5 — every error collected, each naming its origin (file or --set),
// the key path and what was expected. Also --set parsing, file loading and the printer.
#include "core/param_loader.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

namespace swiftlet {
namespace {

enum class Mode { kFast, kSlow, kOff };

struct EkfParams {
  double sigma_a = 0.5;
  int window = 10;
  template <class V>
  void visit(V& v) {
    v.num("sigma_a", sigma_a, 0.0, 10.0, "accelerometer noise density, m/s^2/sqrt(Hz)");
    v.num("window", window, 1, 100, "samples in the window");
  }
};

struct TestParams {
  double gain = 1.5;
  int count = 3;
  bool enabled = false;
  std::string name = "default";
  Eigen::Vector3d offset_m = Eigen::Vector3d(0.1, 0.2, 0.3);
  std::array<double, 4> weights{1.0, 2.0, 3.0, 4.0};
  Mode mode = Mode::kFast;
  EkfParams ekf;
  template <class V>
  void visit(V& v) {
    v.num("gain", gain, 0.0, 100.0, "controller gain, 1/s");
    v.num("count", count, 0, 10, "number of things");
    v.flag("enabled", enabled, "switch");
    v.text("name", name, "label");
    v.num("offset_m", offset_m, -1.0, 1.0, "offset in B, m");
    v.num("weights", weights, 0.0, 50.0, "per-rotor weights");
    v.choice("mode", mode, {{"fast", Mode::kFast}, {"slow", Mode::kSlow}, {"off", Mode::kOff}}, "mode");
    v.section("ekf", ekf);
  }
};

struct Loaded {
  TestParams p;
  std::vector<std::string> errors;
};

Loaded load(const std::string& yaml, const ParamOrigins& origins = ParamOrigins{"f.yaml", {}}) {
  Loaded out;
  read_params(YAML::Load(yaml), origins, out.p, out.errors);
  return out;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& e : v) s += e + "\n";
  return s;
}

// A file in the system temp dir, removed at scope exit.
class TempFile {
 public:
  explicit TempFile(const std::string& text) {
    path_ = (std::filesystem::temp_directory_path() /
             ("swiftlet_param_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++) + ".yaml"))
                .string();
    std::ofstream(path_) << text;
  }
  ~TempFile() { std::remove(path_.c_str()); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  std::string path_;
};

TEST(ParamLoaderTest, MissingKeysKeepDefaults) {
  const Loaded r = load("{}");
  EXPECT_TRUE(r.errors.empty()) << joined(r.errors);
  const TestParams d;
  EXPECT_EQ(r.p.gain, d.gain);
  EXPECT_EQ(r.p.count, d.count);
  EXPECT_EQ(r.p.enabled, d.enabled);
  EXPECT_EQ(r.p.name, d.name);
  EXPECT_EQ(r.p.offset_m, d.offset_m);
  EXPECT_EQ(r.p.weights, d.weights);
  EXPECT_EQ(r.p.mode, d.mode);
  EXPECT_EQ(r.p.ekf.sigma_a, d.ekf.sigma_a);
  EXPECT_EQ(r.p.ekf.window, d.ekf.window);
  // An empty document and a partially filled section behave the same way.
  const Loaded partial = load("ekf:\n  window: 20\n");
  EXPECT_TRUE(partial.errors.empty()) << joined(partial.errors);
  EXPECT_EQ(partial.p.ekf.window, 20);
  EXPECT_EQ(partial.p.ekf.sigma_a, d.ekf.sigma_a);
  EXPECT_EQ(partial.p.gain, d.gain);
}

TEST(ParamLoaderTest, ReadsEveryFieldKind) {
  const Loaded r = load(R"(
gain: 42.5
count: 7
enabled: true
name: hover_test
offset_m: [0.5, -0.25, 1.0]
weights: [10, 20, 30, 40.5]
mode: slow
ekf:
  sigma_a: 2.5
  window: 64
)");
  ASSERT_TRUE(r.errors.empty()) << joined(r.errors);
  EXPECT_EQ(r.p.gain, 42.5);
  EXPECT_EQ(r.p.count, 7);
  EXPECT_TRUE(r.p.enabled);
  EXPECT_EQ(r.p.name, "hover_test");
  EXPECT_EQ(r.p.offset_m, Eigen::Vector3d(0.5, -0.25, 1.0));
  EXPECT_EQ(r.p.weights, (std::array<double, 4>{10.0, 20.0, 30.0, 40.5}));
  EXPECT_EQ(r.p.mode, Mode::kSlow);
  EXPECT_EQ(r.p.ekf.sigma_a, 2.5);
  EXPECT_EQ(r.p.ekf.window, 64);
}

TEST(ParamLoaderTest, RangeBoundsAreInclusive) {
  const Loaded r = load("gain: 0\ncount: 10\noffset_m: [-1, 1, 0]\n");
  EXPECT_TRUE(r.errors.empty()) << joined(r.errors);
  EXPECT_EQ(r.p.gain, 0.0);
  EXPECT_EQ(r.p.count, 10);
}

TEST(ParamLoaderTest, UnknownKeyGivesExactlyOneErrorNamingFileAndPath) {
  const Loaded r = load("ekf:\n  sigmaa: 1.0\n");
  ASSERT_EQ(r.errors.size(), 1u) << joined(r.errors);
  EXPECT_EQ(r.errors[0].rfind("f.yaml: key 'ekf.sigmaa': unknown key", 0), 0u) << r.errors[0];
  EXPECT_TRUE(contains(r.errors[0], "sigma_a")) << "should list the known keys: " << r.errors[0];
  EXPECT_EQ(r.p.ekf.sigma_a, 0.5);

  const Loaded top = load("gian: 3\n");
  ASSERT_EQ(top.errors.size(), 1u) << joined(top.errors);
  EXPECT_EQ(top.errors[0].rfind("f.yaml: key 'gian': unknown key", 0), 0u) << top.errors[0];
}

TEST(ParamLoaderTest, WrongTypesNameKeyAndExpectation) {
  {
    const Loaded r = load("gain: fast\n");
    ASSERT_EQ(r.errors.size(), 1u) << joined(r.errors);
    EXPECT_TRUE(contains(r.errors[0], "f.yaml: key 'gain'")) << r.errors[0];
    EXPECT_TRUE(contains(r.errors[0], "expected a number")) << r.errors[0];
    EXPECT_TRUE(contains(r.errors[0], "'fast'")) << r.errors[0];
    EXPECT_EQ(r.p.gain, 1.5);
  }
  {
    const Loaded r = load("count: 2.5\n");
    ASSERT_EQ(r.errors.size(), 1u) << joined(r.errors);
    EXPECT_TRUE(contains(r.errors[0], "key 'count'")) << r.errors[0];
    EXPECT_TRUE(contains(r.errors[0], "expected an integer")) << r.errors[0];
    EXPECT_EQ(r.p.count, 3);
  }
  {
    const Loaded r = load("offset_m: [1, 2]\n");
    ASSERT_EQ(r.errors.size(), 1u) << joined(r.errors);
    EXPECT_TRUE(contains(r.errors[0], "key 'offset_m'")) << r.errors[0];
    EXPECT_TRUE(contains(r.errors[0], "expected a list of 3 numbers")) << r.errors[0];
    EXPECT_TRUE(contains(r.errors[0], "a list of 2")) << r.errors[0];
    EXPECT_EQ(r.p.offset_m, Eigen::Vector3d(0.1, 0.2, 0.3));
  }
  {
    const Loaded r = load("weights: 3\n");
    ASSERT_EQ(r.errors.size(), 1u) << joined(r.errors);
    EXPECT_TRUE(contains(r.errors[0], "key 'weights'")) << r.errors[0];
    EXPECT_TRUE(contains(r.errors[0], "expected a list of 4 numbers")) << r.errors[0];
  }
  {
    const Loaded r = load("weights: [1, two, 3, 4]\n");
    ASSERT_EQ(r.errors.size(), 1u) << joined(r.errors);
    EXPECT_TRUE(contains(r.errors[0], "key 'weights[1]'")) << r.errors[0];
    EXPECT_EQ(r.p.weights, (std::array<double, 4>{1.0, 2.0, 3.0, 4.0}));  // all or nothing
  }
  {
    const Loaded r = load("enabled: maybe\n");
    ASSERT_EQ(r.errors.size(), 1u) << joined(r.errors);
    EXPECT_TRUE(contains(r.errors[0], "key 'enabled'")) << r.errors[0];
    EXPECT_TRUE(contains(r.errors[0], "expected true or false")) << r.errors[0];
  }
  {
    const Loaded r = load("name: [a, b]\n");
    ASSERT_EQ(r.errors.size(), 1u) << joined(r.errors);
    EXPECT_TRUE(contains(r.errors[0], "key 'name': expected a string")) << r.errors[0];
  }
  {
    const Loaded r = load("mode: medium\n");
    ASSERT_EQ(r.errors.size(), 1u) << joined(r.errors);
    EXPECT_TRUE(contains(r.errors[0], "key 'mode'")) << r.errors[0];
    EXPECT_TRUE(contains(r.errors[0], "fast|slow|off")) << r.errors[0];
    EXPECT_TRUE(contains(r.errors[0], "'medium'")) << r.errors[0];
    EXPECT_EQ(r.p.mode, Mode::kFast);
  }
  {
    const Loaded r = load("ekf: 5\n");
    ASSERT_EQ(r.errors.size(), 1u) << joined(r.errors);
    EXPECT_TRUE(contains(r.errors[0], "f.yaml: key 'ekf': expected a mapping")) << r.errors[0];
  }
}

TEST(ParamLoaderTest, OutOfRangeValuesAreRejected) {
  {
    const Loaded r = load("gain: 100.5\n");
    ASSERT_EQ(r.errors.size(), 1u) << joined(r.errors);
    EXPECT_TRUE(contains(r.errors[0], "f.yaml: key 'gain'")) << r.errors[0];
    EXPECT_TRUE(contains(r.errors[0], "[0, 100]")) << r.errors[0];
    EXPECT_TRUE(contains(r.errors[0], "100.5")) << r.errors[0];
    EXPECT_EQ(r.p.gain, 1.5);
  }
  {
    const Loaded r = load("ekf:\n  window: 0\n");
    ASSERT_EQ(r.errors.size(), 1u) << joined(r.errors);
    EXPECT_TRUE(contains(r.errors[0], "key 'ekf.window'")) << r.errors[0];
    EXPECT_EQ(r.p.ekf.window, 10);
  }
  {
    const Loaded r = load("offset_m: [0, 0, 1.01]\n");
    ASSERT_EQ(r.errors.size(), 1u) << joined(r.errors);
    EXPECT_TRUE(contains(r.errors[0], "key 'offset_m[2]'")) << r.errors[0];
    EXPECT_EQ(r.p.offset_m, Eigen::Vector3d(0.1, 0.2, 0.3));
  }
  {
    const Loaded r = load("gain: .nan\n");  // NaN is never in range
    ASSERT_EQ(r.errors.size(), 1u) << joined(r.errors);
    EXPECT_TRUE(contains(r.errors[0], "key 'gain'")) << r.errors[0];
  }
  {
    const Loaded r = load("gain: .inf\n");
    ASSERT_EQ(r.errors.size(), 1u) << joined(r.errors);
  }
}

TEST(ParamLoaderTest, AllErrorsAreCollected) {
  const Loaded r = load(R"(
gain: -1
count: many
typo: 1
offset_m: [1, 2, 3, 4]
ekf:
  sigma_a: 11
  extra: true
)");
  ASSERT_EQ(r.errors.size(), 6u) << joined(r.errors);
  const std::vector<std::string> keys{"'gain'", "'count'", "'typo'", "'offset_m'", "'ekf.sigma_a'", "'ekf.extra'"};
  for (const auto& k : keys) {
    const auto hits = std::count_if(r.errors.begin(), r.errors.end(), [&](const std::string& e) {
      return contains(e, "key " + k);
    });
    EXPECT_EQ(hits, 1) << k << "\n" << joined(r.errors);
  }
  for (const auto& e : r.errors) EXPECT_EQ(e.rfind("f.yaml: ", 0), 0u) << e;
}

// Found by fuzzing (tests/fuzz/fuzz_params.cpp; the input is tests/fuzz/regressions/params/):
// bytes that are not UTF-8 in a string value passed the loader, and the run then died at start-up
// with nlohmann's "invalid UTF-8 byte" when its configuration went into the recording's JSON.
TEST(ParamLoaderTest, TextThatIsNotUtf8IsAnErrorNamingTheKey) {
  const Loaded r = load("name: tra\xFE\xFF\xFF" "ck\n");
  ASSERT_EQ(r.errors.size(), 1u) << joined(r.errors);
  EXPECT_EQ(r.errors[0], "f.yaml: key 'name': expected UTF-8 text, got bytes that are not");
  EXPECT_EQ(r.p.name, "default");

  const Loaded ok = load("name: \"Z\xC3\xBCrich \xE2\x9C\x93 \xF0\x9D\x84\x9E\"\n");
  EXPECT_TRUE(ok.errors.empty()) << joined(ok.errors);
  EXPECT_EQ(ok.p.name, "Z\xC3\xBCrich \xE2\x9C\x93 \xF0\x9D\x84\x9E");
}

// is_utf8 accepts exactly what the JSON writer accepts: each case agrees with nlohmann's dump().
TEST(ParamLoaderTest, Utf8CheckAgreesWithTheJsonWriter) {
  const std::vector<std::pair<std::string, bool>> cases = {
      {"", true}, {"plain ascii", true}, {"\xC3\xBC", true}, {"\xEF\xBF\xBF", true}, {"\xF4\x8F\xBF\xBF", true},
      {"\xC0\xAF", false},          // overlong '/'
      {"\xE0\x80\xAF", false},      // overlong '/'
      {"\xF0\x80\x80\xAF", false},  // overlong '/'
      {"\xED\xA0\x80", false},      // a UTF-16 surrogate
      {"\xF4\x90\x80\x80", false},  // above U+10FFFF
      {"\xF5\x80\x80\x80", false}, {"\xFE", false}, {"\x80", false},
      {"\xE2\x82", false},           // cut short
      {"a\xC3", false},
  };
  for (const auto& [text, valid] : cases) {
    EXPECT_EQ(is_utf8(text), valid) << testing::PrintToString(text);
    bool dumps = true;
    try {
      (void)nlohmann::json(text).dump();
    } catch (const nlohmann::json::exception&) {
      dumps = false;
    }
    EXPECT_EQ(dumps, valid) << testing::PrintToString(text);
  }
}

TEST(ParamLoaderTest, ApplyOverrideSetsNestedKeys) {
  YAML::Node root = YAML::Load("gain: 2\nekf:\n  window: 5\n");
  ParamOrigins origins{"f.yaml", {}};
  std::string error;
  ASSERT_TRUE(apply_override(root, "ekf.sigma_a=3.25", origins, error)) << error;
  ASSERT_TRUE(apply_override(root, "offset_m=[0.5, 0.5, -0.5]", origins, error)) << error;
  ASSERT_TRUE(apply_override(root, "mode=off", origins, error)) << error;
  ASSERT_TRUE(apply_override(root, "gain=7", origins, error)) << error;  // replaces the file's value
  TestParams p;
  std::vector<std::string> errors;
  read_params(root, origins, p, errors);
  ASSERT_TRUE(errors.empty()) << joined(errors);
  EXPECT_EQ(p.ekf.sigma_a, 3.25);
  EXPECT_EQ(p.ekf.window, 5);  // the sibling from the file survives
  EXPECT_EQ(p.offset_m, Eigen::Vector3d(0.5, 0.5, -0.5));
  EXPECT_EQ(p.mode, Mode::kOff);
  EXPECT_EQ(p.gain, 7.0);
  EXPECT_EQ(origins.where("ekf.sigma_a"), "--set ekf.sigma_a=3.25");
  EXPECT_EQ(origins.where("ekf.window"), "f.yaml");
}

TEST(ParamLoaderTest, ApplyOverrideCreatesMissingSections) {
  YAML::Node root = YAML::Load("{}");
  ParamOrigins origins{"f.yaml", {}};
  std::string error;
  ASSERT_TRUE(apply_override(root, "ekf.window=42", origins, error)) << error;
  TestParams p;
  std::vector<std::string> errors;
  read_params(root, origins, p, errors);
  ASSERT_TRUE(errors.empty()) << joined(errors);
  EXPECT_EQ(p.ekf.window, 42);
}

TEST(ParamLoaderTest, ErrorsFromOverriddenKeysNameTheSetOrigin) {
  YAML::Node root = YAML::Load("gain: 2\n");
  ParamOrigins origins{"f.yaml", {}};
  std::string error;
  ASSERT_TRUE(apply_override(root, "ekf.sigmaa=1", origins, error)) << error;
  ASSERT_TRUE(apply_override(root, "gain=abc", origins, error)) << error;
  ASSERT_TRUE(apply_override(root, "ekf.window=1000", origins, error)) << error;
  TestParams p;
  std::vector<std::string> errors;
  read_params(root, origins, p, errors);
  ASSERT_EQ(errors.size(), 3u) << joined(errors);
  auto find = [&](const std::string& start) {
    return std::any_of(errors.begin(), errors.end(), [&](const std::string& e) { return e.rfind(start, 0) == 0; });
  };
  EXPECT_TRUE(find("--set ekf.sigmaa=1: key 'ekf.sigmaa': unknown key")) << joined(errors);
  EXPECT_TRUE(find("--set gain=abc: key 'gain': expected a number")) << joined(errors);
  EXPECT_TRUE(find("--set ekf.window=1000: key 'ekf.window': expected a value in [1, 100]")) << joined(errors);
}

// An element of an overridden list is still the override's fault, not the file's.
TEST(ParamLoaderTest, ElementErrorsOfOverriddenListNameTheSetOrigin) {
  YAML::Node root = YAML::Load("{}");
  ParamOrigins origins{"f.yaml", {}};
  std::string error;
  ASSERT_TRUE(apply_override(root, "offset_m=[0, 0, 5]", origins, error)) << error;
  TestParams p;
  std::vector<std::string> errors;
  read_params(root, origins, p, errors);
  ASSERT_EQ(errors.size(), 1u) << joined(errors);
  EXPECT_EQ(errors[0].rfind("--set offset_m=[0, 0, 5]: key 'offset_m[2]'", 0), 0u) << errors[0];
}

TEST(ParamLoaderTest, ApplyOverrideRejectsMalformedAssignments) {
  YAML::Node root = YAML::Load("gain: 2\n");
  ParamOrigins origins{"f.yaml", {}};
  for (const std::string bad : {"novalue", "=1", "a..b=1", ".a=1", "a.=1", "gain=[1, 2"}) {
    std::string error;
    EXPECT_FALSE(apply_override(root, bad, origins, error)) << bad;
    EXPECT_TRUE(contains(error, "--set " + bad)) << bad << " -> " << error;
  }
  EXPECT_TRUE(origins.overrides.empty());
  EXPECT_EQ(root["gain"].as<double>(), 2.0);  // untouched
  std::string error;
  YAML::Node list_root = YAML::Load("[1, 2]");
  EXPECT_FALSE(apply_override(list_root, "a=1", origins, error));
}

TEST(ParamLoaderTest, LoadYamlFileMissingFile) {
  const std::string path = "/nonexistent/dir/swiftlet_missing.yaml";
  YAML::Node node;
  std::string error;
  EXPECT_FALSE(load_yaml_file(path, node, error));
  EXPECT_TRUE(contains(error, path)) << error;
}

TEST(ParamLoaderTest, LoadYamlFileSyntaxErrorNamesPathAndLine) {
  TempFile f("gain: 1\nekf:\n  window: [1, 2\n  sigma_a: 3\nname: x\n");
  YAML::Node node;
  std::string error;
  EXPECT_FALSE(load_yaml_file(f.path(), node, error));
  EXPECT_EQ(error.rfind(f.path() + ": line ", 0), 0u) << error;

  TempFile g("a: 1\nb: 2\nc: 3: 4\n");  // illegal map value on line 3
  EXPECT_FALSE(load_yaml_file(g.path(), node, error));
  EXPECT_EQ(error.rfind(g.path() + ": line 3: ", 0), 0u) << error;
}

TEST(ParamLoaderTest, LoadYamlFileTopLevelMustBeAMapping) {
  TempFile f("- 1\n- 2\n");
  YAML::Node node;
  std::string error;
  EXPECT_FALSE(load_yaml_file(f.path(), node, error));
  EXPECT_TRUE(contains(error, f.path())) << error;
  EXPECT_TRUE(contains(error, "mapping")) << error;
}

TEST(ParamLoaderTest, LoadYamlFileReadsAndEmptyFileIsEmptyMap) {
  TempFile f("gain: 9\nekf:\n  sigma_a: 0.25\n");
  YAML::Node node;
  std::string error;
  ASSERT_TRUE(load_yaml_file(f.path(), node, error)) << error;
  TestParams p;
  std::vector<std::string> errors;
  read_params(node, ParamOrigins{f.path(), {}}, p, errors);
  ASSERT_TRUE(errors.empty()) << joined(errors);
  EXPECT_EQ(p.gain, 9.0);
  EXPECT_EQ(p.ekf.sigma_a, 0.25);

  TempFile empty("");
  YAML::Node e;
  ASSERT_TRUE(load_yaml_file(empty.path(), e, error)) << error;
  EXPECT_TRUE(e.IsMap());
  // An override into a loaded empty file works (the root must be a mapping).
  ParamOrigins origins{empty.path(), {}};
  EXPECT_TRUE(apply_override(e, "gain=3", origins, error)) << error;
}

TEST(ParamLoaderTest, PrinterPrintsEveryField) {
  TestParams p;
  p.gain = 0.125;
  p.mode = Mode::kSlow;
  p.name = "quad";
  p.enabled = true;
  const std::vector<std::string> lines = print_params(p);
  const std::vector<std::string> expected{
      "gain = 0.125",
      "count = 3",
      "enabled = true",
      "name = quad",
      "offset_m = [0.1, 0.2, 0.3]",
      "weights = [1, 2, 3, 4]",
      "mode = slow",
      "ekf.sigma_a = 0.5",
      "ekf.window = 10",
  };
  EXPECT_EQ(lines, expected);
}

// Printing then loading what was printed gives the same struct (the log header is reloadable).
TEST(ParamLoaderTest, PrintedValuesRoundTrip) {
  TestParams p;
  p.gain = 12.345678;
  p.offset_m = Eigen::Vector3d(-0.5, 0.75, 0.001);
  p.ekf.window = 33;
  YAML::Node root(YAML::NodeType::Map);
  ParamOrigins origins{"printed", {}};
  for (const std::string& line : print_params(p)) {
    const auto eq = line.find(" = ");
    std::string error;
    ASSERT_TRUE(apply_override(root, line.substr(0, eq) + "=" + line.substr(eq + 3), origins, error)) << error;
  }
  TestParams q;
  q.gain = 0;
  q.ekf.window = 1;
  std::vector<std::string> errors;
  read_params(root, origins, q, errors);
  ASSERT_TRUE(errors.empty()) << joined(errors);
  EXPECT_EQ(q.gain, p.gain);
  EXPECT_EQ(q.offset_m, p.offset_m);
  EXPECT_EQ(q.ekf.window, 33);
}

// std::array / Eigen vectors longer than 16 must be read completely.
struct LongParams {
  std::array<double, 20> samples{};
  template <class V>
  void visit(V& v) {
    v.num("samples", samples, -100.0, 100.0, "twenty values");
  }
};

TEST(ParamLoaderTest, ListsLongerThanSixteenAreReadCompletely) {
  std::string yaml = "samples: [";
  for (int i = 0; i < 20; ++i) yaml += (i ? ", " : "") + std::to_string(i + 1);
  yaml += "]\n";
  LongParams p;
  std::vector<std::string> errors;
  read_params(YAML::Load(yaml), ParamOrigins{"f.yaml", {}}, p, errors);
  ASSERT_TRUE(errors.empty()) << joined(errors);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(p.samples[static_cast<size_t>(i)], i + 1.0) << i;

  // Element 18 is out of range: the error must name it.
  std::string bad = "samples: [";
  for (int i = 0; i < 20; ++i) bad += (i ? ", " : "") + std::string(i == 18 ? "500" : "1");
  bad += "]\n";
  LongParams q;
  errors.clear();
  read_params(YAML::Load(bad), ParamOrigins{"f.yaml", {}}, q, errors);
  ASSERT_EQ(errors.size(), 1u) << joined(errors);
  EXPECT_TRUE(contains(errors[0], "key 'samples[18]'")) << errors[0];
}

}  // namespace
}  // namespace swiftlet
