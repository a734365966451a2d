// SPDX-License-Identifier: Apache-2.0
#include "pipelines/perception/tag_detector.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagCircle21h7.h>
#include <apriltag/tagCircle49h12.h>
#include <apriltag/tagCustom48h12.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

namespace swiftlet::perception {

namespace {

using FamilyPtr = std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)>;

FamilyPtr create_family(TagFamily family) {
  switch (family) {
    case TagFamily::Tag36h11: return {tag36h11_create(), tag36h11_destroy};
    case TagFamily::Tag25h9: return {tag25h9_create(), tag25h9_destroy};
    case TagFamily::Tag16h5: return {tag16h5_create(), tag16h5_destroy};
    case TagFamily::TagStandard41h12: return {tagStandard41h12_create(), tagStandard41h12_destroy};
    case TagFamily::TagStandard52h13: return {tagStandard52h13_create(), tagStandard52h13_destroy};
    case TagFamily::TagCircle21h7: return {tagCircle21h7_create(), tagCircle21h7_destroy};
    case TagFamily::TagCircle49h12: return {tagCircle49h12_create(), tagCircle49h12_destroy};
    case TagFamily::TagCustom48h12: return {tagCustom48h12_create(), tagCustom48h12_destroy};
  }
  throw std::invalid_argument("tag family: unknown value " + std::to_string(static_cast<int>(family)));
}

// libapriltag's quick-decode table holds every code with up to max_hamming bits flipped, 3 slots
// of 16 bytes each (this formula matches the measured growth: tag36h11 at 2 bits 34 MB,
// tagStandard41h12 163 MB, tagCustom48h12 4.4 GB — the last would take the machine down).
double decode_table_bytes(const apriltag_family_t& f, int max_hamming) {
  const double nbits = f.nbits;
  double codes = 1.0;
  if (max_hamming >= 1) codes += nbits;
  if (max_hamming >= 2) codes += nbits * (nbits - 1.0);
  return static_cast<double>(f.ncodes) * codes * 48.0;
}
constexpr double kMaxDecodeTableBytes = 256.0 * 1024 * 1024;

// Side of libapriltag's quad-detection image (its decimation arithmetic).
int decimated_side(int n, double decimate) {
  if (decimate == 1.5) return n / 3 * 2;
  const int f = static_cast<int>(decimate);
  return f <= 1 ? n : 1 + (n - 1) / f;
}

}  // namespace

const char* tag_family_name(TagFamily family) {
  for (const auto& [name, value] : kTagFamilies) {
    if (value == family) return name;
  }
  return "unknown";
}

bool check_tag_detector_params(const TagDetectorParams& p, std::string& key, std::string& what) {
  // libapriltag decimates by 1.5 or by an integer; other fractions misplace the quads (measured:
  // at 2.5 and 3.5 an upright, full-contrast tag is not found at all).
  if (p.decimate != 1.5 && p.decimate != std::floor(p.decimate)) {
    key = "decimate";
    std::ostringstream got;
    got << p.decimate;
    what = "expected 1.5 or an integer (libapriltag), got " + got.str();
    return false;
  }
  const double bytes = decode_table_bytes(*create_family(p.family), p.max_hamming);
  if (bytes > kMaxDecodeTableBytes) {
    const auto mb = [](double b) { return std::to_string(static_cast<long>(b / (1024.0 * 1024.0))); };
    key = "max_hamming";
    what = std::to_string(p.max_hamming) + " with " + tag_family_name(p.family) + " needs a " + mb(bytes) +
           " MB decode table in libapriltag (limit " + mb(kMaxDecodeTableBytes) + " MB); use a smaller max_hamming";
    return false;
  }
  return true;
}

TagFamilyInfo tag_family_info(TagFamily family) {
  const FamilyPtr f = create_family(family);
  return {static_cast<int>(f->ncodes), static_cast<int>(f->nbits), f->width_at_border, f->total_width};
}

std::vector<uint8_t> tag_cells(TagFamily family, int id) {
  const FamilyPtr f = create_family(family);
  if (id < 0 || id >= static_cast<int>(f->ncodes)) {
    throw std::invalid_argument(std::string(tag_family_name(family)) + ": id " + std::to_string(id) +
                                " out of range [0, " + std::to_string(f->ncodes - 1) + "]");
  }
  image_u8_t* im = apriltag_to_image(f.get(), id);
  std::vector<uint8_t> cells(static_cast<size_t>(im->width) * static_cast<size_t>(im->height));
  for (int y = 0; y < im->height; ++y) {
    std::memcpy(cells.data() + static_cast<size_t>(y) * static_cast<size_t>(im->width),
                im->buf + static_cast<long>(y) * im->stride, static_cast<size_t>(im->width));
  }
  // Debian's libapriltag exports only the detector API, not image_u8_destroy(); the image is two
  // plain heap blocks (the struct and its pixels), so free() releases it the same way.
  std::free(im->buf);
  std::free(im);
  return cells;
}

TagDetector::TagDetector(const TagDetectorParams& params)
    : params_(params), family_(create_family(params.family)) {
  std::string key, what;
  if (!check_tag_detector_params(params, key, what)) throw std::invalid_argument(key + ": " + what);
  detector_ = apriltag_detector_create();
  detector_->quad_decimate = static_cast<float>(params.decimate);
  detector_->quad_sigma = static_cast<float>(params.sigma);
  detector_->refine_edges = params.refine_edges;
  detector_->decode_sharpening = params.decode_sharpening;
  detector_->nthreads = params.nthreads;
  apriltag_detector_add_family_bits(detector_, family_.get(), params.max_hamming);
  blurs_input_ = params.sigma != 0.0 && params.decimate == 1.0;
}

TagDetector::~TagDetector() { apriltag_detector_destroy(detector_); }

TagDetectResult TagDetector::detect(const GrayImageView& image, std::span<TagDetection> out) {
  TagDetectResult result;
  if (!image.valid()) {
    result.image_ok = false;
    return result;
  }
  // libapriltag crashes when its quad-detection image is under 3 px on a side (measured); no tag
  // fits in such an image anyway.
  if (decimated_side(image.width, params_.decimate) < 3 || decimated_side(image.height, params_.decimate) < 3) {
    return result;
  }
  const uint8_t* pixels = image.data;
  int stride = image.stride;
  if (blurs_input_) {
    const size_t n = static_cast<size_t>(image.width) * static_cast<size_t>(image.height);
    if (scratch_.size() < n) scratch_.resize(n);
    for (int y = 0; y < image.height; ++y) {
      std::memcpy(scratch_.data() + static_cast<size_t>(y) * static_cast<size_t>(image.width),
                  image.data + static_cast<long>(y) * image.stride, static_cast<size_t>(image.width));
    }
    pixels = scratch_.data();
    stride = image.width;
  }
  // libapriltag's image type is not const-correct; it writes only in the blur case copied above.
  image_u8_t im{image.width, image.height, stride, const_cast<uint8_t*>(pixels)};
  zarray_t* detections = apriltag_detector_detect(detector_, &im);

  const int capacity = static_cast<int>(out.size());
  for (int i = 0; i < zarray_size(detections); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(detections, i, &det);
    if (det->decision_margin < params_.min_decision_margin) continue;
    ++result.found;
    TagDetection d;
    d.id = det->id;
    d.family = params_.family;
    for (int k = 0; k < 4; ++k) d.corners_px[static_cast<size_t>(k)] = Eigen::Vector2d(det->p[k][0], det->p[k][1]);
    d.center_px = Eigen::Vector2d(det->c[0], det->c[1]);
    d.decision_margin = det->decision_margin;
    d.hamming = det->hamming;
    if (result.count < capacity) {
      out[static_cast<size_t>(result.count++)] = d;
      continue;
    }
    // Full: the weakest decode gives way (a false positive must not hide the pad).
    int weakest = -1;
    for (int k = 0; k < capacity; ++k) {
      if (weakest < 0 || out[static_cast<size_t>(k)].decision_margin < out[static_cast<size_t>(weakest)].decision_margin) {
        weakest = k;
      }
    }
    if (weakest >= 0 && d.decision_margin > out[static_cast<size_t>(weakest)].decision_margin) {
      out[static_cast<size_t>(weakest)] = d;
    }
  }
  apriltag_detections_destroy(detections);
  return result;
}

}  // namespace swiftlet::perception
