// SPDX-License-Identifier: Apache-2.0
// `swiftlet detect tag IMAGE...`: the flight tag detector (same TagDetectorParams defaults) on
// image files, so users can check their own pads and cameras offline. Options are validated by
// the same Params loader as the YAML (one message naming the option). Output per image, in
// argument order: a table, or with --json one line per image (JSON Lines):
//   {"file": "a.png", "detections": [{"id": 0, "family": "tag36h11",
//    "corners": [[x,y],[x,y],[x,y],[x,y]], "center": [x,y], "decision_margin": m}]}
// with libapriltag's corner order and pixel coordinates (pipelines/perception/tag_detector.hpp).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "core/param_loader.hpp"
#include "pipelines/perception/tag_detector.hpp"
#include "tasks/commands.hpp"

namespace swiftlet::tasks {

namespace {

// Files far beyond a pad's worth of tags: the detector keeps the strongest.
constexpr int kMaxDetectionsPerImage = 1024;

// Corners to 1e-4 px (as the published regression files): finer digits carry no information.
double px(double v) { return std::round(v * 1e4) / 1e4; }

nlohmann::ordered_json to_json(const std::string& file, const perception::TagDetection* d, int n) {
  nlohmann::ordered_json out;
  out["file"] = file;
  out["detections"] = nlohmann::ordered_json::array();
  for (int i = 0; i < n; ++i) {
    nlohmann::ordered_json j;
    j["id"] = d[i].id;
    j["family"] = perception::tag_family_name(d[i].family);
    j["corners"] = nlohmann::ordered_json::array();
    for (const auto& c : d[i].corners_px) j["corners"].push_back({px(c.x()), px(c.y())});
    j["center"] = {px(d[i].center_px.x()), px(d[i].center_px.y())};
    j["decision_margin"] = std::round(d[i].decision_margin * 1e3) / 1e3;
    out["detections"].push_back(j);
  }
  return out;
}

void print_table(const std::string& file, const perception::TagDetection* d, int n) {
  std::printf("%s: %d tag%s\n", file.c_str(), n, n == 1 ? "" : "s");
  if (n == 0) return;
  std::printf("  %5s  %-16s %7s %6s  %-18s  %s\n", "id", "family", "hamming", "margin", "center (x y)",
              "corners 0..3 (x y)");
  for (int i = 0; i < n; ++i) {
    char center[64];
    std::snprintf(center, sizeof center, "(%.2f %.2f)", d[i].center_px.x(), d[i].center_px.y());
    std::printf("  %5d  %-16s %7d %6.1f  %-18s ", d[i].id, perception::tag_family_name(d[i].family), d[i].hamming,
                d[i].decision_margin, center);
    for (const auto& c : d[i].corners_px) std::printf(" (%.2f %.2f)", c.x(), c.y());
    std::printf("\n");
  }
}

}  // namespace

int run_detect_tag(const DetectTagArgs& args) {
  namespace fs = std::filesystem;
  // The options become a YAML mapping read by the flight parameters' own visit(): same ranges,
  // same defaults for what is not given.
  YAML::Node node(YAML::NodeType::Map);
  ParamOrigins origins;
  origins.file = "swiftlet detect tag";
  const auto set = [&](const char* key, const char* option, const std::string& value) {
    if (value.empty()) return;
    node[key] = value;  // a scalar: its text is parsed (and checked) by the loader
    origins.overrides[key] = std::string(option) + " " + value;
  };
  set("family", "--family", args.family);
  set("decimate", "--decimate", args.decimate);
  set("max_hamming", "--max-hamming", args.max_hamming);
  if (!args.refine_edges.empty()) {
    node["refine_edges"] = args.refine_edges == "1";
    origins.overrides["refine_edges"] = "--refine-edges " + args.refine_edges;
  }
  perception::TagDetectorParams params;
  std::vector<std::string> errors;
  read_params(node, origins, params, errors);
  if (!errors.empty()) return bad_input(errors.front());
  std::string key, what;
  if (!perception::check_tag_detector_params(params, key, what)) {
    return bad_input(origins.where(key) + ": key '" + key + "': " + what);
  }

  for (const auto& file : args.images) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) return bad_input(file + ": no such image file");
    if (!cv::haveImageReader(file)) return bad_input(file + ": not an image format OpenCV can read");
  }

  perception::TagDetector detector(params);
  std::vector<perception::TagDetection> detections(kMaxDetectionsPerImage);
  for (const auto& file : args.images) {
    const cv::Mat image = cv::imread(file, cv::IMREAD_GRAYSCALE);
    if (image.empty() || image.type() != CV_8UC1) return bad_input(file + ": cannot decode the image");
    const perception::GrayImageView view{image.cols, image.rows, static_cast<int>(image.step[0]), image.data};
    const perception::TagDetectResult r = detector.detect(view, detections);
    if (args.json) {
      std::cout << to_json(file, detections.data(), r.count).dump() << "\n";
    } else {
      print_table(file, detections.data(), r.count);
    }
    std::cout.flush();
  }
  return kExitOk;
}

}  // namespace swiftlet::tasks
