// SPDX-License-Identifier: Apache-2.0
// AprilTag detection (App. F.2.2) with Debian's libapriltag 3.3: the detector and the tag family
// are created once, in the constructor (which throws std::invalid_argument on parameters the
// library cannot honour: start-up only); detect() then reads a borrowed grayscale image and
// writes into a caller-provided fixed-capacity span. The flight task (tag_detector, 20 Hz) and
// `swiftlet detect tag` use the same TagDetectorParams defaults.
//
// Allocation: libapriltag allocates and frees internally on every detect() call (its image
// pyramid, union-find, quad and detection lists); that cannot be avoided with this library,
// which is why detection runs in its own on-frame task outside the rate loop. Our side does
// not allocate in detect(), except once for the scratch copy of the first (or a larger) frame
// when sigma != 0 and decimate == 1 — the one configuration where libapriltag blurs its input
// in place (measured), which would otherwise modify the caller's pixels.
//
// Corners are reported as libapriltag gives them, in its order and pixel convention:
// - order: the corners wrap counter-clockwise as seen in the image, starting at the bottom-left
//   corner of the tag as printed (as apriltag_to_image() renders it, top row first): 0 bottom-
//   left, 1 bottom-right, 2 top-right, 3 top-left. They are the corners of the family's border
//   square (tag36h11: the outer edge of the black border, 8 of the 10 cells of the printed tag;
//   the "reversed border" families such as tagStandard41h12: the inner border square).
// - pixel convention: (0, 0) is the top-left corner of the top-left pixel, so the centre of
//   pixel (u, v) is at (u + 0.5, v + 0.5) — half a pixel off OpenCV's (measured; see
//   tag_pose.hpp, which converts).
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "pipelines/perception/gray_image_view.hpp"

struct apriltag_detector;
struct apriltag_family;

namespace swiftlet::perception {

// The families libapriltag ships, less tag36h10 (superseded by tag36h11, same size, more
// distance). The small ones (16h5, 25h9) are detectable from further away at a higher false
// positive rate; tagCustom48h12 leaves room in its centre for a nested tag (close range).
enum class TagFamily : uint8_t {
  Tag36h11,
  Tag25h9,
  Tag16h5,
  TagStandard41h12,
  TagStandard52h13,
  TagCircle21h7,
  TagCircle49h12,
  TagCustom48h12,
};

inline constexpr std::array<std::pair<const char*, TagFamily>, 8> kTagFamilies{{
    {"tag36h11", TagFamily::Tag36h11},
    {"tag25h9", TagFamily::Tag25h9},
    {"tag16h5", TagFamily::Tag16h5},
    {"tagStandard41h12", TagFamily::TagStandard41h12},
    {"tagStandard52h13", TagFamily::TagStandard52h13},
    {"tagCircle21h7", TagFamily::TagCircle21h7},
    {"tagCircle49h12", TagFamily::TagCircle49h12},
    {"tagCustom48h12", TagFamily::TagCustom48h12},
}};

// libapriltag's name of the family ("tag36h11").
const char* tag_family_name(TagFamily family);

struct TagDetectorParams {
  TagFamily family = TagFamily::Tag36h11;
  // Bit errors corrected when decoding. 2 is the library's recommendation; each step multiplies
  // the decode table (tag36h11 at 2: 34 MB), so the three largest families
  // (tagStandard52h13, tagCircle49h12, tagCustom48h12) only fit with 1 (checked at start-up).
  int max_hamming = 2;
  // Quads are found on the image decimated by this factor; decoding stays at full resolution.
  // 3 for the 752x480 down camera: 2.0 ms per frame against 4.7 ms at 2 and 16 ms at 1
  // (BM_TagDetectDecimate, one core of the loaded 2-core machine), so the 5 ms budget holds with
  // margin; with refine_edges the corners stay within 0.2 px of the truth, and a tag is found
  // down to a 34 px border square (decimate 2: 24 px): the sim's 1.2 m pad tag from 12 m at
  // f = 376 px (measured on rendered frames).
  double decimate = 3.0;
  // Snap decimated quad edges to the full-resolution gradient: restores corner accuracy after
  // decimation (0.36 -> 0.15 px at decimate 3) for ~10 % more time.
  bool refine_edges = true;
  double sigma = 0.0;               // Gaussian blur of the quad image, px; negative sharpens
  double decode_sharpening = 0.25;  // library default: helps small tags decode
  // One thread: the machine has two cores and the renderer/simulator needs the other one.
  int nthreads = 1;
  // Detections decoded with a weaker margin are dropped. The real tag photos in
  // tests/data/apriltag decode at 45..193 and the sim's pad at 180..190; 20 keeps all of them
  // and drops decodes that barely clear the bit threshold.
  double min_decision_margin = 20.0;
  // Memory for one frame's allocations (libapriltag allocates per frame) on the detector task's
  // thread: a per-frame arena (core/heap.hpp), so detection never reaches the heap in flight.
  // 0: the heap. Not used with nthreads > 1 (the worker threads free what the caller allocated).
  double arena_mb = 16.0;  // the sim's 752x480 frames peak at ~2 MB (summary tag_detector.arena)

  template <class V> void visit(V& v) {
    static_assert(kTagFamilies.size() == 8);
    v.choice("family", family,
             {kTagFamilies[0], kTagFamilies[1], kTagFamilies[2], kTagFamilies[3], kTagFamilies[4], kTagFamilies[5],
              kTagFamilies[6], kTagFamilies[7]},
             "tag family on the pad (libapriltag names)");
    v.num("max_hamming", max_hamming, 0, 2, "bit errors corrected when decoding (libapriltag bits_corrected)");
    v.num("decimate", decimate, 1.0, 8.0, "quad detection on the image decimated by this: 1.5 or an integer");
    v.flag("refine_edges", refine_edges, "snap quad edges to full-resolution gradients (after decimation)");
    v.num("sigma", sigma, -10.0, 10.0, "Gaussian blur of the quad-detection image, px (negative: sharpen)");
    v.num("decode_sharpening", decode_sharpening, 0.0, 10.0, "sharpening of the sampled bits when decoding");
    v.num("nthreads", nthreads, 1, 64, "libapriltag worker threads");
    v.num("min_decision_margin", min_decision_margin, 0.0, 255.0, "detections with a smaller decision margin are dropped");
    v.num("arena_mb", arena_mb, 0.0, 4096.0, "per-frame arena for the detector thread's allocations, MB (0: the heap)");
  }
};

// Constraints of the library that ranges cannot express. Returns false with the offending key
// (as in visit()) and what is wrong; config loaders call it to report "key: what" like any other
// bad value, the TagDetector constructor throws std::invalid_argument("key: what").
bool check_tag_detector_params(const TagDetectorParams& params, std::string& key, std::string& what);

struct TagDetection {
  int id = -1;
  TagFamily family = TagFamily::Tag36h11;
  std::array<Eigen::Vector2d, 4> corners_px{};  // libapriltag's order and pixel convention (above)
  Eigen::Vector2d center_px = Eigen::Vector2d::Zero();  // the homography's image of the tag centre
  double decision_margin = 0.0;  // mean distance of the data bits from the threshold, grey levels
  int hamming = 0;               // bit errors corrected
};

struct TagDetectResult {
  int count = 0;  // detections written
  int found = 0;  // detections passing min_decision_margin; > count when the span was too small
  bool image_ok = true;  // false: the view was empty or inconsistent (nothing was read)
};

// Geometry of a family's printed tag, in cells.
struct TagFamilyInfo {
  int ncodes = 0;
  int nbits = 0;
  int width_at_border = 0;  // side of the square whose corners the detector reports
  int total_width = 0;      // side of the whole printed tag including its white margin
};
TagFamilyInfo tag_family_info(TagFamily family);

// The printed tag `id` as libapriltag renders it: total_width² cells, row-major, top row first,
// 0 black / 255 white. For textures and test images (allocates). Throws on an id out of range.
std::vector<uint8_t> tag_cells(TagFamily family, int id);

class TagDetector {
 public:
  explicit TagDetector(const TagDetectorParams& params = {});
  ~TagDetector();
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  // Tags in `image`, in libapriltag's order. When more than out.size() pass the margin, the
  // ones with the largest decision margins are kept. Not thread-safe: one detector per thread.
  TagDetectResult detect(const GrayImageView& image, std::span<TagDetection> out);

  const TagDetectorParams& params() const { return params_; }

 private:
  TagDetectorParams params_;
  std::unique_ptr<apriltag_family, void (*)(apriltag_family*)> family_;
  apriltag_detector* detector_ = nullptr;
  bool blurs_input_ = false;     // libapriltag would blur the caller's pixels in place
  std::vector<uint8_t> scratch_;  // their copy, when it would
};

}  // namespace swiftlet::perception
