// SPDX-License-Identifier: Apache-2.0
// `swiftlet latency ...`: the perception-latency model of App. C (pipelines/analysis/) for design
// trade-offs. `table` recomputes Table C.1 beside the printed values; `tolerance --speed V` gives
// τ̄ (C.8) at V and the sensor's margin; `speed` gives v̄ (C.9), for an event camera with (C.14);
// `sensitivity` the partial derivatives of v̄ (Sec. C.7); `plot c3|c4|c5|c10 --out PNG` writes the
// figure's curves as CSV and JSON beside the PNG and has tools/latency/plot_latency.py draw them.
// Range and latency are --range / --latency, or come from --sensor's camera: mono (C.10, the bounds
// of Sec. C.9.2), stereo (C.11, Sec. C.10.2), event (Sec. C.11.1, and (C.14) solved with (C.9)).
// A camera option the chosen path does not use is refused, like an unknown key. Bad input: one
// line on stderr, exit 2.
#include <spawn.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipelines/analysis/latency_model.hpp"
#include "pipelines/analysis/table_c1.hpp"
#include "tasks/cli/commands.hpp"


namespace swiftlet::cli {

namespace {

namespace an = analysis;
using Json = nlohmann::ordered_json;

// Thrown by the checks below; run_latency turns it into one line and exit 2.
struct BadInput {
  std::string message;
};

std::string num(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

// --- Options -------------------------------------------------------------------------------------

struct OptionSpec {
  const char* name;
  std::optional<double> LatencyArgs::*field;
  bool allow_zero;
};

// Every numeric option, checked when given (finite, positive or non-negative) whether used or not.
constexpr OptionSpec kModelOptions[] = {
    {"--range", &LatencyArgs::range_m, false},         {"--latency", &LatencyArgs::latency_s, true},
    {"--speed", &LatencyArgs::speed_mps, false},       {"--accel", &LatencyArgs::accel_mps2, false},
    {"--radius", &LatencyArgs::radius_m, false},
};
constexpr OptionSpec kCameraOptions[] = {
    {"--obstacle-size", &LatencyArgs::obstacle_size_m, false},
    {"--fov-deg", &LatencyArgs::fov_deg, false},
    {"--resolution-px", &LatencyArgs::resolution_px, false},
    {"--pixels-needed", &LatencyArgs::pixels_needed_px, false},
    {"--focal-px", &LatencyArgs::focal_px, false},
    {"--baseline", &LatencyArgs::baseline_m, false},
    {"--disparity-error-px", &LatencyArgs::disparity_error_px, false},
    {"--depth-error", &LatencyArgs::depth_error, false},
    {"--frame-rate", &LatencyArgs::frame_rate_hz, false},
    {"--exposure", &LatencyArgs::exposure_s, true},
    {"--transfer-time", &LatencyArgs::transfer_s, true},
    {"--frames-needed", &LatencyArgs::frames_needed, false},
    {"--datasheet-latency", &LatencyArgs::datasheet_latency_s, false},
    {"--event-shift-px", &LatencyArgs::event_shift_px, false},
    {"--obstacle-radius", &LatencyArgs::obstacle_radius_m, false},
};

void check_value(const OptionSpec& o, double x) {
  if (!std::isfinite(x)) throw BadInput{std::string(o.name) + ": expected a finite number, got " + num(x)};
  if (o.allow_zero ? x < 0.0 : x <= 0.0) {
    throw BadInput{std::string(o.name) + ": expected a " + (o.allow_zero ? "non-negative" : "positive") +
                   " number, got " + num(x)};
  }
}

// Reads the camera options, remembering which were used; whatever was given and not used is
// refused at the end (finish()), naming the option and the sensor.
class CameraOptions {
 public:
  explicit CameraOptions(const LatencyArgs& args) : args_(args) {}

  std::optional<double> get(const char* name) {
    for (const OptionSpec& o : kCameraOptions) {
      if (std::string(o.name) != name) continue;
      used_.insert(o.name);
      return args_.*o.field;
    }
    return std::nullopt;
  }
  double required(const char* name, const std::string& why) {
    const std::optional<double> v = get(name);
    if (!v) throw BadInput{"missing " + std::string(name) + " (" + why + ")"};
    return *v;
  }
  double value_or(const char* name, double fallback) { return get(name).value_or(fallback); }

  void finish() const {
    for (const OptionSpec& o : kCameraOptions) {
      if (!(args_.*o.field) || used_.count(o.name) != 0) continue;
      if (args_.sensor.empty()) throw BadInput{std::string(o.name) + ": a camera option needs --sensor mono|stereo|event"};
      throw BadInput{std::string(o.name) + ": not used by --sensor " + args_.sensor + " here" +
                     (args_.range_m && is_range_option(o.name) ? " (--range is given)" : "") +
                     (args_.latency_s && !is_range_option(o.name) ? " (--latency is given)" : "")};
    }
  }

 private:
  static bool is_range_option(const std::string& name) {
    for (const char* r : {"--obstacle-size", "--fov-deg", "--resolution-px", "--pixels-needed", "--baseline",
                          "--disparity-error-px", "--depth-error"}) {
      if (name == r) return true;
    }
    return false;
  }
  const LatencyArgs& args_;
  std::set<std::string> used_;
};

// --- The model's inputs, from the options --------------------------------------------------------

struct LatencyCase {
  double latency_s = 0.0;
  std::string source;  // "given", "lower bound, C.9.2", ...
};

struct Model {
  std::string sensor;
  double range_m = 0.0;
  std::string range_source;
  an::Agility agility;
  std::vector<LatencyCase> latencies;  // frame cameras and given latencies; empty for the event camera
  bool event = false;
  an::EventCamera camera;
  double processing_s = 0.0;  // event: added to (C.14)
};

double image_range(CameraOptions& cam, bool event, double size_m) {
  const double fov_deg = cam.required("--fov-deg", "the range from the image (C.10)");
  if (fov_deg >= 180.0) throw BadInput{"--fov-deg: expected below 180, got " + num(fov_deg)};
  const an::ImageGeometry image{fov_deg * std::numbers::pi / 180.0,
                                cam.required("--resolution-px", "the range from the image (C.10)")};
  if (event) return an::event_sensing_range_m(size_m, cam.value_or("--event-shift-px", 1.0), image);
  const double n = cam.required("--pixels-needed", "the pixels N the obstacle must span (C.10)");
  if (n > image.resolution_px) throw BadInput{"--pixels-needed: more than --resolution-px (" + num(n) + ")"};
  return an::mono_sensing_range_m(size_m, n, image);
}

Model resolve(const LatencyArgs& args, bool need_latency) {
  for (const OptionSpec& o : kModelOptions) {
    if (args.*o.field) check_value(o, *(args.*o.field));
  }
  for (const OptionSpec& o : kCameraOptions) {
    if (args.*o.field) check_value(o, *(args.*o.field));
  }
  if (!args.sensor.empty() && args.sensor != "mono" && args.sensor != "stereo" && args.sensor != "event") {
    throw BadInput{"--sensor: unknown sensor '" + args.sensor + "' (expected mono, stereo or event)"};
  }
  if (!args.accel_mps2) throw BadInput{"missing --accel (the maximum lateral acceleration, m/s^2)"};
  Model m;
  m.sensor = args.sensor;
  m.agility = {*args.accel_mps2, args.radius_m.value_or(0.75)};
  CameraOptions cam(args);

  if (args.range_m) {
    m.range_m = *args.range_m;
    m.range_source = "given";
  } else if (args.sensor == "mono" || args.sensor == "event") {
    m.range_m = image_range(cam, args.sensor == "event", cam.value_or("--obstacle-size", 0.5));
    m.range_source = args.sensor == "mono" ? "C.10" : "C.10 with N = 10 du (Sec. C.11.1)";
  } else if (args.sensor == "stereo") {
    const an::StereoRig rig{cam.required("--focal-px", "the stereo range (C.11)"),
                            cam.required("--baseline", "the stereo range (C.11)"),
                            cam.value_or("--disparity-error-px", 1.0)};
    const double k = cam.value_or("--depth-error", 0.05);
    if (k > 1.0) throw BadInput{"--depth-error: a fraction of the depth, at most 1, got " + num(k)};
    m.range_m = an::stereo_sensing_range_m(rig, k);
    m.range_source = "C.11";
  } else {
    throw BadInput{"missing --range (or --sensor mono|stereo|event with its camera's parameters)"};
  }

  if (args.sensor == "event") {
    m.event = true;
    m.camera = {cam.required("--focal-px", "the event camera's latency (C.14)"), cam.value_or("--obstacle-radius", 0.5),
                cam.value_or("--event-shift-px", 1.0)};
    m.processing_s = args.latency_s.value_or(0.0);
  } else if (args.latency_s) {
    m.latencies.push_back({*args.latency_s, "given"});
  } else if (args.sensor == "mono") {
    const double rate = cam.required("--frame-rate", "the latency bounds (C.9.2), or give --latency");
    const double frames = cam.value_or("--frames-needed", 2.0);
    if (frames != std::floor(frames)) throw BadInput{"--frames-needed: expected a whole number, got " + num(frames)};
    const an::FrameTiming timing{1.0 / rate, cam.value_or("--exposure", 0.0), cam.value_or("--transfer-time", 0.0),
                                 static_cast<int>(frames)};
    if (timing.exposure_s > timing.frame_period_s) throw BadInput{"--exposure: longer than a frame period"};
    if (timing.transfer_s > timing.frame_period_s) throw BadInput{"--transfer-time: longer than a frame period"};
    const an::LatencyBounds b = an::mono_latency_bounds(timing);
    m.latencies.push_back({b.lower_s, "lower bound, C.9.2"});
    m.latencies.push_back({b.upper_s, "upper bound, C.9.2"});
  } else if (args.sensor == "stereo") {
    const double rate = cam.required("--frame-rate", "the latency bounds (C.10.2), or give --latency");
    const std::optional<double> worst = cam.get("--datasheet-latency");
    const an::LatencyBounds b = an::stereo_latency_bounds(rate, worst.value_or(0.0));
    m.latencies.push_back({b.lower_s, "one frame, C.10.2"});
    if (worst) m.latencies.push_back({b.upper_s, "datasheet, C.10.2"});
  } else if (need_latency) {
    throw BadInput{"missing --latency (or --sensor mono|stereo|event with its camera's parameters)"};
  }
  cam.finish();
  return m;
}

Json model_json(const std::string& command, const Model& m) {
  Json j;
  j["command"] = command;
  j["sensor"] = m.sensor.empty() ? Json(nullptr) : Json(m.sensor);
  j["range_m"] = m.range_m;
  j["range_source"] = m.range_source;
  j["accel_mps2"] = m.agility.accel_mps2;
  j["radius_m"] = m.agility.radius_m;
  j["avoidance_time_s"] = an::avoidance_time_s(m.agility);
  if (m.event) {
    j["event_camera"] = {{"focal_px", m.camera.focal_px},
                         {"obstacle_radius_m", m.camera.obstacle_radius_m},
                         {"event_shift_px", m.camera.event_shift_px},
                         {"approach_m", an::event_approach_m(m.range_m, m.camera)},
                         {"processing_latency_s", m.processing_s}};
  }
  return j;
}

void print_model(const Model& m) {
  std::printf("range s = %.4g m (%s), max lateral acceleration u = %.4g m/s^2, r = %.4g m: avoidance time "
              "t_s = %.4f s (C.6)\n",
              m.range_m, m.range_source.c_str(), m.agility.accel_mps2, m.agility.radius_m,
              an::avoidance_time_s(m.agility));
  if (m.event) {
    std::printf("event camera: f = %.4g px, r_o = %.4g m, du = %.4g px: an edge at d = s fires after an approach of "
                "%.4f m (C.13)%s\n",
                m.camera.focal_px, m.camera.obstacle_radius_m, m.camera.event_shift_px,
                an::event_approach_m(m.range_m, m.camera),
                m.processing_s > 0.0 ? (", plus " + num(m.processing_s) + " s of processing").c_str() : "");
  }
}

// --- speed, tolerance, sensitivity ---------------------------------------------------------------

int run_speed(const LatencyArgs& args) {
  const Model m = resolve(args, true);
  Json j = model_json("speed", m);
  Json cases = Json::array();
  if (m.event) {
    const an::EventSpeed e = an::event_max_speed(m.range_m, m.agility, m.camera, m.processing_s);
    cases.push_back({{"latency_s", e.feasible ? Json(e.latency_s) : Json(nullptr)},
                     {"latency_source", "C.14 at d = s, solved with C.9"},
                     {"speed_mps", e.speed_mps},
                     {"time_to_contact_s", e.feasible ? Json(e.time_to_contact_s) : Json(nullptr)},
                     {"feasible", e.feasible}});
  } else {
    for (const LatencyCase& c : m.latencies) {
      const double v = an::max_speed_mps({m.range_m, c.latency_s}, m.agility);
      cases.push_back({{"latency_s", c.latency_s},
                       {"latency_source", c.source},
                       {"speed_mps", v},
                       {"time_to_contact_s", an::time_to_contact_s(m.range_m, v)},
                       {"feasible", true}});
    }
  }
  j["cases"] = cases;
  if (args.json) {
    std::cout << j.dump() << "\n";
    return kExitOk;
  }
  print_model(m);
  for (const Json& c : cases) {
    if (!c["feasible"].get<bool>()) {
      std::printf("  no speed is safe: the edge fires only once the time to contact is spent\n");
      continue;
    }
    std::printf("  latency %.4f s (%s): max safe speed %.2f m/s (C.9), time to contact %.4f s\n",
                c["latency_s"].get<double>(), c["latency_source"].get<std::string>().c_str(),
                c["speed_mps"].get<double>(), c["time_to_contact_s"].get<double>());
  }
  return kExitOk;
}

int run_tolerance(const LatencyArgs& args) {
  if (!args.speed_mps) throw BadInput{"missing --speed (the forward speed at which to find the tolerable latency)"};
  const Model m = resolve(args, false);
  const double v = *args.speed_mps;
  const double tau_max = an::max_latency_s(m.range_m, v, m.agility);
  Json j = model_json("tolerance", m);
  j["speed_mps"] = v;
  j["time_to_contact_s"] = an::time_to_contact_s(m.range_m, v);
  j["max_latency_s"] = tau_max;
  j["avoidable"] = tau_max >= 0.0;
  Json cases = Json::array();
  std::vector<LatencyCase> latencies = m.latencies;
  if (m.event) {
    latencies.push_back({an::event_latency_s(m.range_m, v, m.camera) + m.processing_s, "C.14 at d = s"});
  }
  for (const LatencyCase& c : latencies) {
    cases.push_back({{"latency_s", c.latency_s},
                     {"latency_source", c.source},
                     {"margin_s", tau_max - c.latency_s},
                     {"safe", tau_max - c.latency_s >= 0.0}});
  }
  j["cases"] = cases;
  if (args.json) {
    std::cout << j.dump() << "\n";
    return kExitOk;
  }
  print_model(m);
  std::printf("at %.4g m/s: time to contact %.4f s (C.3), tolerable latency %.4f s (C.8)%s\n", v,
              an::time_to_contact_s(m.range_m, v), tau_max,
              tau_max < 0.0 ? ": too fast for any sensor (more range or agility needed)" : "");
  for (const Json& c : cases) {
    std::printf("  latency %.4f s (%s): margin %+.4f s, %s\n", c["latency_s"].get<double>(),
                c["latency_source"].get<std::string>().c_str(), c["margin_s"].get<double>(),
                c["safe"].get<bool>() ? "avoids" : "collides");
  }
  return kExitOk;
}

int run_sensitivity(const LatencyArgs& args) {
  if (args.sensor == "event") {
    throw BadInput{"sensitivity: an event camera's latency depends on speed and range (C.14); Sec. C.7's analysis "
                   "holds the latency fixed: give --latency without --sensor event"};
  }
  const Model m = resolve(args, true);
  Json j = model_json("sensitivity", m);
  Json cases = Json::array();
  for (const LatencyCase& c : m.latencies) {
    const an::SpeedSensitivity s = an::speed_sensitivity({m.range_m, c.latency_s}, m.agility);
    cases.push_back({{"latency_s", c.latency_s},
                     {"latency_source", c.source},
                     {"speed_mps", s.speed_mps},
                     {"d_speed_d_range_per_s", s.d_range_per_s},
                     {"d_speed_d_latency_mps2", s.d_latency_mps2},
                     {"d_speed_d_accel_s", s.d_accel_s},
                     {"d_speed_d_radius_per_s", s.d_radius_per_s},
                     {"elasticity", {{"range", s.elasticity_range},
                                     {"latency", s.elasticity_latency},
                                     {"accel", s.elasticity_accel},
                                     {"radius", s.elasticity_radius}}}});
  }
  j["cases"] = cases;
  if (args.json) {
    std::cout << j.dump() << "\n";
    return kExitOk;
  }
  print_model(m);
  for (const Json& c : cases) {
    const Json& e = c["elasticity"];
    std::printf("  latency %.4f s (%s): max safe speed %.2f m/s (C.9)\n", c["latency_s"].get<double>(),
                c["latency_source"].get<std::string>().c_str(), c["speed_mps"].get<double>());
    std::printf("    d v / d s   = %+9.4f (m/s)/m          %+.3f %% per %%\n", c["d_speed_d_range_per_s"].get<double>(),
                e["range"].get<double>());
    std::printf("    d v / d tau = %+9.4f (m/s)/s          %+.3f %% per %%\n", c["d_speed_d_latency_mps2"].get<double>(),
                e["latency"].get<double>());
    std::printf("    d v / d u   = %+9.4f (m/s)/(m/s^2)    %+.3f %% per %%\n", c["d_speed_d_accel_s"].get<double>(),
                e["accel"].get<double>());
    std::printf("    d v / d r   = %+9.4f (m/s)/m          %+.3f %% per %%\n", c["d_speed_d_radius_per_s"].get<double>(),
                e["radius"].get<double>());
  }
  return kExitOk;
}

// --- table ---------------------------------------------------------------------------------------

int run_table(const LatencyArgs& args) {
  const an::TableC1CaseStudy study;
  const auto entries = an::reproduce_table_c1(study);
  if (args.json) {
    for (int row = 0; row < an::kTableC1Rows; ++row) {
      const an::TableC1PublishedRow& printed = an::kTableC1Published[static_cast<size_t>(row)];
      Json j;
      j["row"] = row + 1;
      j["sensor"] = an::sensor_key(printed.sensor);
      j["range_m"] = printed.range_m;
      j["latency_s"] = printed.latency_s;
      Json list = Json::array();
      for (const an::TableC1Entry& e : entries) {
        if (e.row != row) continue;
        j["model_range_m"] = e.range_m;
        j["model_latency_s"] = e.latency_s;
        Json x = {{"accel_mps2", e.accel_mps2},           {"published_mps", e.published_mps},
                  {"computed_mps", e.computed_mps},       {"delta_mps", e.computed_mps - e.published_mps},
                  {"match", e.match}};
        if (e.note != nullptr) x["note"] = e.note;
        if (!std::isnan(e.alt_range_m)) {
          x["alt_range_m"] = e.alt_range_m;
          x["alt_computed_mps"] = e.alt_computed_mps;
          x["alt_match"] = e.alt_match;
        }
        list.push_back(x);
      }
      if (printed.sensor == an::TableSensor::MonoEvent) {
        j["latency_match"] = std::abs(j["model_latency_s"].get<double>() - printed.latency_s) <=
                             an::kTableC1LatencyTolerance_s + 1e-12;
        j["focal_px"] = study.event_camera.focal_px;
        j["obstacle_radius_m"] = study.event_camera.obstacle_radius_m;
        j["event_shift_px"] = study.event_camera.event_shift_px;
      }
      j["radius_m"] = study.radius_m;
      j["entries"] = list;
      std::cout << j.dump() << "\n";
    }
    return kExitOk;
  }

  std::printf("Table C.1 (Falanga 2020, Sec. C.4.4, p. 83): max safe speed in m/s, printed | computed by (C.9),\n"
              "the event rows by (C.9) with (C.14); '*' marks an entry not within %.2f m/s of the printed one.\n",
              an::kTableC1Tolerance_mps);
  std::printf("r = %.2f m; frame rows: lower bound, mean, upper bound of range and latency (mono %.3g-%.3g m, "
              "%.3f-%.3f s;\nstereo %.3g-%.3g m, 1/60-%.3f s); event rows: %.3g-%.3g m, f = %.0f px (\"VGA, 4 mm\", "
              "backed out of these rows), r_o = %.2f m, du = %.0f px.\n\n",
              study.radius_m, study.mono_range.lower_m, study.mono_range.upper_m, study.mono_latency.lower_s,
              study.mono_latency.upper_s, study.stereo_range.lower_m, study.stereo_range.upper_m,
              study.stereo_latency.upper_s, study.event_range.lower_m, study.event_range.upper_m,
              study.event_camera.focal_px, study.event_camera.obstacle_radius_m, study.event_camera.event_shift_px);
  std::printf("%-13s %5s %7s", "sensor", "s [m]", "tau [s]");
  for (double u : an::kTableC1Accel_mps2) std::printf("   %-17s", ("u = " + num(u) + " m/s^2").c_str());
  std::printf("\n");
  for (int row = 0; row < an::kTableC1Rows; ++row) {
    const an::TableC1PublishedRow& printed = an::kTableC1Published[static_cast<size_t>(row)];
    std::printf("%-13s %5.1f %7.3f", an::sensor_label(printed.sensor), printed.range_m, printed.latency_s);
    double tau_e = 0.0;
    for (int a = 0; a < 4; ++a) {
      const an::TableC1Entry* e = nullptr;
      for (const an::TableC1Entry& x : entries) {
        if (x.row == row && x.accel_index == a) e = &x;
      }
      if (e == nullptr) {
        std::printf("   %-17s", "-");
        continue;
      }
      tau_e = e->latency_s;
      std::printf("   %6.2f | %7.3f%s", e->published_mps, e->computed_mps, e->match ? " " : "*");
    }
    if (printed.sensor == an::TableSensor::MonoEvent) std::printf("   tau_E %.4f s", tau_e);
    std::printf("\n");
  }

  int matched = 0, by_alt = 0;
  std::map<an::TableSensor, std::pair<int, int>> per_sensor;
  std::vector<const char*> notes;
  std::printf("\nnot reproduced at the row's parameters:\n");
  for (const an::TableC1Entry& e : entries) {
    auto& [ok, all] = per_sensor[e.sensor];
    ++all;
    if (e.match) {
      ++matched;
      ++ok;
      continue;
    }
    size_t k = 0;
    while (k < notes.size() && std::string(notes[k]) != (e.note ? e.note : "")) ++k;
    if (k == notes.size()) notes.push_back(e.note ? e.note : "");
    std::printf("  %s s = %.1f m, tau = %.3f s, u = %g: printed %.2f, computed %.3f", an::sensor_label(e.sensor),
                e.range_m, e.latency_s, e.accel_mps2, e.published_mps, e.computed_mps);
    if (!std::isnan(e.alt_range_m)) {
      by_alt += e.alt_match ? 1 : 0;
      std::printf("; at s = %.1f m %.3f%s", e.alt_range_m, e.alt_computed_mps, e.alt_match ? ", matches" : "");
    }
    std::printf(" [%zu]\n", k + 1);
  }
  for (size_t k = 0; k < notes.size(); ++k) std::printf("  [%zu] %s\n", k + 1, notes[k]);
  std::printf("\n%d of %d printed speeds reproduced within %.2f m/s", matched, an::kTableC1Entries,
              an::kTableC1Tolerance_mps);
  const char* sep = " (";
  for (const auto& [sensor, counts] : per_sensor) {
    std::printf("%s%s %d/%d", sep, an::sensor_label(sensor), counts.first, counts.second);
    sep = ", ";
  }
  std::printf("); of the other %d, %d reproduce at the range their note gives.\n", an::kTableC1Entries - matched,
              by_alt);
  return kExitOk;
}

// --- plot ----------------------------------------------------------------------------------------

struct Series {
  std::string id, label;
  std::vector<std::pair<double, double>> xy;
};
struct Panel {
  std::string title;
  std::vector<Series> series;
};
struct Figure {
  Json spec;  // titles, labels, limits, spans: what plot_latency.py reads besides the curves
  std::vector<Panel> panels;
};

std::vector<double> grid(double from, double to, double step) {
  std::vector<double> x;
  for (int i = 0; from + i * step <= to + 1e-9 * step; ++i) x.push_back(from + i * step);
  return x;
}

std::string unit_label(double u) { return "u = " + num(u) + " m/s²"; }

// Figs. C.3 and C.4 are drawn for r = 0.5 m (their captions); the thesis does not list its curves'
// ranges and agilities here, so these are Table C.1's.
constexpr double kFigureRadius_m = 0.5;
constexpr double kFigureRanges_m[] = {2.0, 5.0, 8.0};
constexpr double kFigureAccels_mps2[] = {10.0, 25.0, 50.0, 200.0};

Figure figure_c3() {
  Figure f;
  f.spec = {{"title", "Fig. C.3: the largest tolerable latency (C.8), r = 0.5 m"},
            {"x_label", "speed v̂₁ [m/s]"},
            {"y_label", "max. latency τ̄ [s]"},
            {"y_lim", Json::array({-0.2, 0.8})},
            {"hlines", Json::array({0.0})},
            {"shade_below", 0.0},
            {"caption", "below 0: no sensor is fast enough at that speed (more range or agility needed)"}};
  for (double s : kFigureRanges_m) {
    Panel p{"s = " + num(s) + " m", {}};
    for (double u : kFigureAccels_mps2) {
      Series ser{"s" + num(s) + "_u" + num(u), unit_label(u), {}};
      for (double v : grid(0.5, 40.0, 0.1)) ser.xy.emplace_back(v, an::max_latency_s(s, v, {u, kFigureRadius_m}));
      p.series.push_back(ser);
    }
    f.panels.push_back(p);
  }
  return f;
}

Figure figure_c4() {
  Figure f;
  const an::TableC1CaseStudy study;
  f.spec = {{"title", "Fig. C.4: the largest safe speed (C.9), r = 0.5 m"},
            {"x_label", "latency τ [s]"},
            {"y_label", "max. speed v̄₁ [m/s]"},
            {"vspans", Json::array({Json{{"from", study.mono_latency.lower_s},
                                         {"to", study.mono_latency.upper_s},
                                         {"label", "mono frame (C.4.2)"}},
                                    Json{{"from", study.stereo_latency.lower_s},
                                         {"to", study.stereo_latency.upper_s},
                                         {"label", "stereo frame (C.4.2)"}}})},
            {"caption", "shaded: the latency bounds of Table C.1's frame cameras"}};
  for (double s : kFigureRanges_m) {
    Panel p{"s = " + num(s) + " m", {}};
    for (double u : kFigureAccels_mps2) {
      Series ser{"s" + num(s) + "_u" + num(u), unit_label(u), {}};
      for (double tau : grid(0.0, 0.2, 0.001)) ser.xy.emplace_back(tau, an::max_speed_mps({s, tau}, {u, kFigureRadius_m}));
      p.series.push_back(ser);
    }
    f.panels.push_back(p);
  }
  return f;
}

Figure figure_c5() {
  // Sec. C.7's operating point: s = 2.5 m, τ = 0.05 s, ū = 50 m/s² and (Figs. C.3-C.4's) r = 0.5 m
  // give the quoted v̄ = 10 m/s.
  const an::Perception p0{2.5, 0.05};
  const an::Agility a0{50.0, 0.5};
  Figure f;
  f.spec = {{"title", "Fig. C.5: sensitivity of the safe speed v̄₁ (C.9)"},
            {"x_label", "change of the parameter [%]"},
            {"y_label", "change of v̄₁ [%]"},
            {"hlines", Json::array({0.0})},
            {"caption", "each parameter varied alone around s = 2.5 m, τ = 0.05 s, ū₂ = 50 m/s², r = 0.5 m (v̄₁ = " +
                            num(an::max_speed_mps(p0, a0)) + " m/s)"}};
  Panel p{"", {}};
  // The figure's three; r, which `sensitivity` also reports, is held (towards r = 0 v̄ → s / τ, +400 %).
  const std::pair<an::SpeedParameter, const char*> params[] = {{an::SpeedParameter::Range, "sensing range s"},
                                                               {an::SpeedParameter::Latency, "latency τ"},
                                                               {an::SpeedParameter::Accel, "max. lateral accel. ū₂"}};
  for (const auto& [which, label] : params) {
    Series ser{label, label, {}};
    for (double pct : grid(-100.0, 100.0, 1.0)) ser.xy.emplace_back(pct, an::speed_change_pct(p0, a0, which, pct));
    p.series.push_back(ser);
  }
  f.panels.push_back(p);
  return f;
}

Figure figure_c10() {
  const an::EventCamera cam = an::TableC1CaseStudy{}.event_camera;
  Figure f;
  f.spec = {{"title", "Fig. C.10: event-camera latency τ_E (C.14), VGA, 4 mm (f = " + num(cam.focal_px) + " px)"},
            {"x_label", "distance to the obstacle d [m]"},
            {"y_label", "latency τ_E [s]"},
            {"y_log", true},
            {"caption", "f backed out of Table C.1's event rows; r_o = " + num(cam.obstacle_radius_m) +
                            " m, Δu = " + num(cam.event_shift_px) + " px"}};
  Panel p{"", {}};
  for (double v : {1.0, 2.0, 5.0, 10.0, 20.0}) {
    Series ser{"v" + num(v), "v̂₁ = " + num(v) + " m/s", {}};
    for (double d : grid(0.5, 10.0, 0.05)) ser.xy.emplace_back(d, an::event_latency_s(d, v, cam));
    p.series.push_back(ser);
  }
  f.panels.push_back(p);
  return f;
}

int run_plot(const LatencyArgs& args) {
  namespace fs = std::filesystem;
  static const std::map<std::string, std::function<Figure()>> kFigures = {
      {"c3", figure_c3}, {"c4", figure_c4}, {"c5", figure_c5}, {"c10", figure_c10}};
  if (args.figure.empty()) throw BadInput{"missing FIG (c3, c4, c5 or c10)"};
  const auto it = kFigures.find(args.figure);
  if (it == kFigures.end()) throw BadInput{"unknown figure '" + args.figure + "' (expected c3, c4, c5 or c10)"};
  if (args.out.empty()) throw BadInput{"missing --out PNG"};
  const fs::path png(args.out);
  if (png.extension() != ".png") throw BadInput{"--out: " + args.out + ": expected a .png file"};
  std::error_code ec;
  if (png.has_parent_path()) fs::create_directories(png.parent_path(), ec);
  if (ec) throw BadInput{png.parent_path().string() + ": cannot create (" + ec.message() + ")"};

  Figure f = it->second();
  fs::path csv = png, spec = png;
  csv.replace_extension(".csv");
  spec.replace_extension(".json");
  {
    std::ofstream out(csv);
    out.precision(10);
    out << "series,x,y\n";
    for (const Panel& p : f.panels) {
      for (const Series& s : p.series) {
        for (const auto& [x, y] : s.xy) out << s.id << ',' << x << ',' << y << '\n';
      }
    }
    if (!out) throw BadInput{csv.string() + ": cannot write"};
  }
  f.spec["figure"] = args.figure;
  f.spec["csv"] = csv.filename().string();
  Json panels = Json::array();
  for (const Panel& p : f.panels) {
    Json series = Json::array();
    for (const Series& s : p.series) series.push_back({{"id", s.id}, {"label", s.label}});
    panels.push_back({{"title", p.title}, {"series", series}});
  }
  f.spec["panels"] = panels;
  {
    std::ofstream out(spec);
    out << f.spec.dump(1) << "\n";
    if (!out) throw BadInput{spec.string() + ": cannot write"};
  }

  const std::string script = tools_dir() + "/latency/plot_latency.py";
  if (!fs::exists(script)) throw BadInput{script + ": missing"};
  // Debian's interpreter explicitly: that is where python3-matplotlib is installed.
  const int rc = spawn_and_wait({"/usr/bin/python3", script, spec.string(), "--out", png.string()});
  if (rc != 0) {
    std::cerr << "swiftlet: error: " << script << " exited with " << rc << " (the curves are in " << csv.string()
              << ")\n";
    return rc == 2 ? kExitBadInput : kExitMissionFailed;
  }
  std::printf("wrote %s (curves: %s, %s)\n", png.string().c_str(), csv.string().c_str(), spec.string().c_str());
  return kExitOk;
}

}  // namespace

int run_latency(const LatencyArgs& args) {
  try {
    if (args.command == "table") return run_table(args);
    if (args.command == "speed") return run_speed(args);
    if (args.command == "tolerance") return run_tolerance(args);
    if (args.command == "sensitivity") return run_sensitivity(args);
    if (args.command == "plot") return run_plot(args);
    return bad_input("latency: unknown command '" + args.command + "'");
  } catch (const BadInput& e) {
    return bad_input(e.message);
  }
}

}  // namespace swiftlet::cli
