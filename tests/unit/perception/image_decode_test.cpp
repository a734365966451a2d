// SPDX-License-Identifier: Apache-2.0
// The detectors' image-file gate (perception::decode_gray_image): the accepted formats decode to
// grey, anything else is one error and never reaches OpenCV's other decoders (GDCM aborted on
// tests/fuzz/regressions/tag_image/gdcm_assert_dicm_at_128.bin).
#include "pipelines/perception/image_decode.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

namespace swiftlet::perception {
namespace {

std::vector<uint8_t> encode(const cv::Mat& image, const char* ext) {
  std::vector<uint8_t> bytes;
  EXPECT_TRUE(cv::imencode(ext, image, bytes)) << ext;
  return bytes;
}

TEST(ImageDecode, TheAcceptedFormatsDecodeToGrey) {
  cv::Mat image(24, 32, CV_8UC1);
  cv::randu(image, 0, 255);
  for (const char* ext : {".png", ".pgm", ".bmp", ".tiff", ".jpg"}) {
    std::string error;
    const cv::Mat back = decode_gray_image(encode(image, ext), error);
    ASSERT_FALSE(back.empty()) << ext << ": " << error;
    EXPECT_EQ(back.type(), CV_8UC1) << ext;
    EXPECT_EQ(back.size(), image.size()) << ext;
    if (std::string(ext) != ".jpg") {  // lossless
      EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0) << ext;
    }
  }
}

TEST(ImageDecode, OtherBytesAreOneErrorWithoutDecoding) {
  std::string error;
  EXPECT_TRUE(decode_gray_image({}, error).empty());
  EXPECT_EQ(error, "empty file");
  for (const std::string& text : {std::string("not an image\n"), std::string("P4\xff\xff"), std::string("GIF89a")}) {
    const std::vector<uint8_t> bytes(text.begin(), text.end());
    EXPECT_TRUE(decode_gray_image(bytes, error).empty()) << text;
    EXPECT_EQ(error, "not a PNG, JPEG, PNM, BMP or TIFF image") << text;
  }
  std::ifstream in(std::string(SWIFTLET_SOURCE_DIR) + "/tests/fuzz/regressions/tag_image/gdcm_assert_dicm_at_128.bin",
                   std::ios::binary);
  std::vector<uint8_t> dicom(135);
  ASSERT_TRUE(in.read(reinterpret_cast<char*>(dicom.data()), 135));
  EXPECT_EQ(in.peek(), std::char_traits<char>::eof());
  EXPECT_TRUE(decode_gray_image(dicom, error).empty());  // reaching GDCM would abort the test
  EXPECT_EQ(error, "not a PNG, JPEG, PNM, BMP or TIFF image");
}

TEST(ImageDecode, ATruncatedPngIsADecodeError) {
  cv::Mat image(24, 32, CV_8UC1, cv::Scalar(7));
  std::vector<uint8_t> bytes = encode(image, ".png");
  bytes.resize(40);
  std::string error;
  EXPECT_TRUE(decode_gray_image(bytes, error).empty());
  EXPECT_NE(error.find("cannot decode"), std::string::npos) << error;
}

}  // namespace
}  // namespace swiftlet::perception
