// SPDX-License-Identifier: Apache-2.0
// `swiftlet detect gap IMAGE... --camera FILE.yaml`: the flight gap detector (GapDetectorParams
// defaults unless FILE has a `gap_detector:` section) with FILE's camera and pattern (`gap:`,
// defaults otherwise). Each image is searched whole (no tracking between files). Per image a
// table, or with --json one line:
//   {"file": "a.png", "detections": [{"corners": [[x,y] x 8], "p_CG_m": [x,y,z],
//    "q_CG_wxyz": [w,x,y,z], "reproj_err_px": e, "edge_points": n}]}
// corners in msg::GapDescription::pattern_corners_G() order (outer 4, inner 4), OpenCV pixels;
// the pose of the gap frame G in the camera frame C (pipelines/perception/gap_detector.hpp).
//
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
#include <fstream>
#include <iostream>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "core/param_loader.hpp"
#include "core/msg/camera.hpp"
#include "core/msg/gap_description.hpp"
#include "core/msg/vehicle.hpp"
#include "pipelines/perception/gap_detector.hpp"
#include "pipelines/perception/image_decode.hpp"
#include "pipelines/perception/tag_detector.hpp"
#include "tasks/cli/commands.hpp"

namespace swiftlet::cli {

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

// What `--camera FILE` may hold.
struct DetectGapFile {
  msg::CameraDescription camera;
  msg::GapDescription gap;
  perception::GapDetectorParams gap_detector;
  template <class V> void visit(V& v) {
    v.section("camera", camera);
    v.section("gap", gap);
    v.section("gap_detector", gap_detector);
  }
};

nlohmann::ordered_json to_json(const std::string& file, const perception::GapDetection* d) {
  nlohmann::ordered_json out;
  out["file"] = file;
  out["detections"] = nlohmann::ordered_json::array();
  if (d == nullptr) return out;
  nlohmann::ordered_json j;
  j["corners"] = nlohmann::ordered_json::array();
  for (const auto& c : d->corners_px) j["corners"].push_back({px(c.x()), px(c.y())});
  const Eigen::Vector3d p = d->T_CG.translation();
  const Eigen::Quaterniond q(d->T_CG.linear());
  // 0.1 mm and 1e-6: the detector's own accuracy is far coarser.
  const auto mm = [](double v) { return std::round(v * 1e4) / 1e4; };
  const auto unit = [](double v) { return std::round(v * 1e6) / 1e6; };
  j["p_CG_m"] = {mm(p.x()), mm(p.y()), mm(p.z())};
  j["q_CG_wxyz"] = {unit(q.w()), unit(q.x()), unit(q.y()), unit(q.z())};
  j["reproj_err_px"] = px(d->reproj_err_px);
  j["edge_points"] = d->edge_points_used;
  out["detections"].push_back(j);
  return out;
}

void print_table(const std::string& file, const perception::GapDetection* d) {
  if (d == nullptr) {
    std::printf("%s: no gap\n", file.c_str());
    return;
  }
  const Eigen::Vector3d p = d->T_CG.translation();
  const Eigen::Quaterniond q(d->T_CG.linear());
  std::printf("%s: gap, reprojection error %.3f px, %d edge points\n", file.c_str(), d->reproj_err_px,
              d->edge_points_used);
  std::printf("  p_CG (m)      %9.4f %9.4f %9.4f\n", p.x(), p.y(), p.z());
  std::printf("  q_CG (wxyz)   %9.6f %9.6f %9.6f %9.6f\n", q.w(), q.x(), q.y(), q.z());
  std::printf("  outer corners");
  for (size_t k = 0; k < 4; ++k) std::printf(" (%.2f %.2f)", d->corners_px[k].x(), d->corners_px[k].y());
  std::printf("\n  inner corners");
  for (size_t k = 4; k < 8; ++k) std::printf(" (%.2f %.2f)", d->corners_px[k].x(), d->corners_px[k].y());
  std::printf("\n");
}

// The file's bytes, or "" + error (perception::decode_gray_image checks the format).
bool read_bytes(const std::string& file, std::vector<uint8_t>& bytes, std::string& error) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    error = "no such image file";
    return false;
  }
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  const std::streamoff size = in.tellg();
  if (!in || size < 0) {
    error = "cannot read the file";
    return false;
  }
  bytes.resize(static_cast<size_t>(size));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), size)) {
    error = "cannot read the file";
    return false;
  }
  return true;
}

// Every image is checked before the first is detected in: one bad file, one error, no output.
bool check_images(const std::vector<std::string>& images, int& rc) {
  std::vector<uint8_t> bytes;
  for (const auto& file : images) {
    std::string error;
    if (!read_bytes(file, bytes, error) || !(error = perception::image_format_error(bytes)).empty()) {
      rc = bad_input(file + ": " + error);
      return false;
    }
  }
  return true;
}

cv::Mat read_gray_image(const std::string& file, std::string& error) {
  std::vector<uint8_t> bytes;
  if (!read_bytes(file, bytes, error)) return {};
  return perception::decode_gray_image(bytes, error);
}

}  // namespace

int run_detect_gap(const DetectGapArgs& args) {
  YAML::Node root;
  std::string err;
  if (!load_yaml_file(args.camera_file, root, err)) return bad_input(err);
  if (!root.IsMap() || !root["camera"]) {
    return bad_input(args.camera_file + ": expected a 'camera:' section (as in config/vehicles/*.yaml)");
  }
  DetectGapFile cfg;
  std::vector<std::string> errors;
  // A vehicle file (config/vehicles/*.yaml) is taken as it is: its camera is the camera. Anything
  // else is read strictly, as a camera file with optional gap: and gap_detector: sections.
  {
    msg::VehicleDescription vehicle;
    std::vector<std::string> vehicle_errors;
    read_params(root, ParamOrigins{args.camera_file, {}}, vehicle, vehicle_errors);
    if (vehicle_errors.empty()) {
      YAML::Node camera_only(YAML::NodeType::Map);
      camera_only["camera"] = root["camera"];
      root = camera_only;
    }
  }
  read_params(root, ParamOrigins{args.camera_file, {}}, cfg, errors);
  if (!errors.empty()) return bad_input(errors.front());
  std::string key, what;
  if (!msg::check_gap_description(cfg.gap, key, what)) {
    return bad_input(args.camera_file + ": key 'gap." + key + "': " + what);
  }
  int rc = kExitOk;
  if (!check_images(args.images, rc)) return rc;

  perception::GapDetector detector(cfg.gap_detector, cfg.camera, cfg.gap);
  for (const auto& file : args.images) {
    std::string error;
    const cv::Mat image = read_gray_image(file, error);
    if (image.empty()) return bad_input(file + ": " + error);
    if (image.cols != cfg.camera.width_px || image.rows != cfg.camera.height_px) {
      return bad_input(file + ": " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                       " image, but the camera in " + args.camera_file + " is " + std::to_string(cfg.camera.width_px) +
                       "x" + std::to_string(cfg.camera.height_px));
    }
    const perception::GrayImageView view{image.cols, image.rows, static_cast<int>(image.step[0]), image.data};
    detector.reset();
    perception::GapDetection det;
    const bool found = detector.detect(view, det);
    if (args.json) {
      std::cout << to_json(file, found ? &det : nullptr).dump() << "\n";
    } else {
      print_table(file, found ? &det : nullptr);
    }
    std::cout.flush();
  }
  return kExitOk;
}

int run_detect_tag(const DetectTagArgs& args) {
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

  int rc = kExitOk;
  if (!check_images(args.images, rc)) return rc;

  // The settings used, on stderr (stdout stays one table or JSON line per image): the flight's
  // decimation is chosen for a 752x480 camera at the exploration height and misses small tags in
  // large photos.
  std::cerr << "swiftlet detect tag: family " << perception::tag_family_name(params.family) << ", decimate "
            << params.decimate << ", refine-edges " << (params.refine_edges ? 1 : 0) << ", max-hamming "
            << params.max_hamming << (args.decimate.empty() ? " (the flight's settings)" : "") << "\n";
  if (params.decimate > 1.0) {
    std::cerr << "swiftlet detect tag: quads are searched at 1/" << params.decimate
              << " resolution; for small tags try --decimate 1\n";
  }
  perception::TagDetector detector(params);
  std::vector<perception::TagDetection> detections(kMaxDetectionsPerImage);
  for (const auto& file : args.images) {
    std::string error;
    const cv::Mat image = read_gray_image(file, error);
    if (image.empty()) return bad_input(file + ": " + error);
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

}  // namespace swiftlet::cli
