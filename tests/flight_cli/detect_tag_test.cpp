// SPDX-License-Identifier: Apache-2.0
// `swiftlet detect tag` as users run it: JSON per image (JSON Lines) with libapriltag's corners
// on the real photos of tests/data/apriltag, the readable table, and bad input -> exit 2.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/run_swiftlet.hpp"

namespace swiftlet::testing {
namespace {

using ::testing::HasSubstr;

const std::string kImageA = std::string(SWIFTLET_DATA_DIR) + "/apriltag/33369213973_9d9bb4cc96_c";
const std::string kImageB = std::string(SWIFTLET_DATA_DIR) + "/apriltag/34085369442_304b6bafd9_c";


std::vector<nlohmann::ordered_json> json_lines(const std::string& text) {
  std::vector<nlohmann::ordered_json> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) lines.push_back(nlohmann::ordered_json::parse(line));
  }
  return lines;
}

std::vector<std::vector<double>> published_corners(const std::string& txt) {
  std::ifstream in(txt);
  std::vector<std::vector<double>> tags;
  std::string line;
  while (std::getline(in, line)) {
    int id = 0;
    std::vector<double> c(8);
    if (std::sscanf(line.c_str(), "%d, (%lf %lf), (%lf %lf), (%lf %lf), (%lf %lf)", &id, &c[0], &c[1], &c[2], &c[3],
                    &c[4], &c[5], &c[6], &c[7]) == 9) {
      tags.push_back(c);
    }
  }
  return tags;
}

TEST(DetectTag, JsonReproducesThePublishedCorners) {
  const RunResult r = run_stdout("detect tag " + kImageA + ".jpg --json --decimate 1 --refine-edges 0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto lines = json_lines(r.output);
  ASSERT_EQ(lines.size(), 1u) << r.output;
  const nlohmann::ordered_json& j = lines[0];
  EXPECT_EQ(j.at("file"), kImageA + ".jpg");
  const auto published = published_corners(kImageA + ".txt");
  ASSERT_EQ(j.at("detections").size(), published.size());
  for (const auto& d : j.at("detections")) {
    // Exactly the documented keys, in the documented order.
    std::vector<std::string> keys;
    for (const auto& [k, v] : d.items()) keys.push_back(k);
    EXPECT_THAT(keys, ::testing::ElementsAre("id", "family", "corners", "center", "decision_margin"));
    EXPECT_EQ(d.at("id"), 0);
    EXPECT_EQ(d.at("family"), "tag36h11");
    EXPECT_GT(d.at("decision_margin").get<double>(), 20.0);
    ASSERT_EQ(d.at("corners").size(), 4u);
    // The published tag this one is (every corner within 0.5 px, in the same order).
    int matches = 0;
    for (const auto& p : published) {
      bool all = true;
      for (size_t k = 0; k < 4; ++k) {
        const double dx = d["corners"][k][0].get<double>() - p[2 * k];
        const double dy = d["corners"][k][1].get<double>() - p[2 * k + 1];
        all = all && dx * dx + dy * dy <= 0.25;
      }
      matches += all ? 1 : 0;
    }
    EXPECT_EQ(matches, 1) << d.dump();
    // The centre lies inside the quad's bounding box.
    double xmin = 1e9, xmax = -1e9;
    for (const auto& c : d["corners"]) {
      xmin = std::min(xmin, c[0].get<double>());
      xmax = std::max(xmax, c[0].get<double>());
    }
    EXPECT_GT(d["center"][0].get<double>(), xmin);
    EXPECT_LT(d["center"][0].get<double>(), xmax);
  }
}

TEST(DetectTag, OneJsonLinePerImageInArgumentOrder) {
  const RunResult r = run_stdout("detect tag " + kImageB + ".jpg " + kImageA + ".jpg --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto lines = json_lines(r.output);
  ASSERT_EQ(lines.size(), 2u) << r.output;
  EXPECT_EQ(lines[0].at("file"), kImageB + ".jpg");
  EXPECT_EQ(lines[1].at("file"), kImageA + ".jpg");
  // Flight defaults (decimate 3) still find the larger tags of the photos.
  EXPECT_GE(lines[1].at("detections").size(), 3u);
}

// With the flight's settings the user is told which they are and how to find small tags, on
// stderr: stdout stays one JSON line per image.
TEST(DetectTag, SaysWhichSettingsItUsed) {
  const RunResult r = run_swiftlet("detect tag " + kImageA + ".jpg --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("decimate 3,"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("try --decimate 1"), std::string::npos) << r.output;
  EXPECT_EQ(json_lines(run_stdout("detect tag " + kImageA + ".jpg --json").output).size(), 1u);
  EXPECT_EQ(run_swiftlet("detect tag " + kImageA + ".jpg --decimate 1").output.find("try --decimate"), std::string::npos);
}

TEST(DetectTag, ReadableTableWithoutJson) {
  const RunResult r = run_stdout("detect tag " + kImageA + ".jpg --decimate 1 --refine-edges 0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr(kImageA + ".jpg: 12 tags"));
  EXPECT_THAT(r.output, HasSubstr("tag36h11"));
  EXPECT_THAT(r.output, HasSubstr("(760.89 429.09)"));  // a published corner, 2 decimals
}

TEST(DetectTag, ImageWithoutTagsIsNotAnError) {
  const auto dir = fresh_dir("detect_none");
  const auto pgm = dir / "grey.pgm";
  {
    std::ofstream out(pgm, std::ios::binary);
    out << "P5\n64 48\n255\n" << std::string(64 * 48, '\x80');
  }
  const RunResult r = run_stdout("detect tag " + pgm.string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto lines = json_lines(r.output);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_TRUE(lines[0].at("detections").empty());
}

void expect_bad(const std::string& args, const std::string& must_mention) {
  const RunResult r = run_swiftlet(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
  EXPECT_THAT(r.output, HasSubstr("error")) << args;
  EXPECT_THAT(r.output, HasSubstr(must_mention)) << args << "\n" << r.output;
}

TEST(DetectTag, BadInputExitsTwo) {
  const std::string img = kImageA + ".jpg";
  expect_bad("detect tag /nonexistent/pad.png", "/nonexistent/pad.png");
  expect_bad("detect tag " + img + " /nonexistent/second.png --json", "/nonexistent/second.png");
  const auto dir = fresh_dir("detect_bad");
  const auto fake = dir / "fake.jpg";
  std::ofstream(fake) << "not an image\n";
  expect_bad("detect tag " + fake.string(), fake.string());
  const auto broken = dir / "broken.png";
  std::ofstream(broken, std::ios::binary) << "\x89PNG\r\n\x1a\n truncated";
  expect_bad("detect tag " + broken.string(), broken.string());
  expect_bad("detect tag " + dir.string(), dir.string());  // a directory
  // Found by fuzz_tag_image: OpenCV's GDCM decoder aborted on it (SIGABRT, not exit 2).
  expect_bad("detect tag " + std::string(SWIFTLET_SOURCE_DIR) + "/tests/fuzz/regressions/tag_image/gdcm_assert_dicm_at_128.bin",
             "not a PNG, JPEG, PNM, BMP or TIFF image");
  expect_bad("detect tag " + img + " --family tag36h12", "family");
  expect_bad("detect tag " + img + " --decimate 0", "decimate");
  expect_bad("detect tag " + img + " --decimate 2.5", "decimate");
  expect_bad("detect tag " + img + " --decimate fast", "decimate");
  expect_bad("detect tag " + img + " --refine-edges 2", "refine-edges");
  expect_bad("detect tag " + img + " --max-hamming 3", "max_hamming");
  expect_bad("detect tag " + img + " --family tagCustom48h12", "max_hamming");
  expect_bad("detect tag", "images");
  expect_bad("detect tag " + img + " --jsn", "--jsn");
}

}  // namespace
}  // namespace swiftlet::testing
