// encode_png: lossless for gray and BGR images, refuses other types (png_encode.h).
#include "rcc/executive/png_encode.h"

#include <png.h>

#include <gtest/gtest.h>

#include <stdexcept>

namespace rcc::executive {
namespace {

// Decodes with libpng into the requested format (an independent reader, not our encoder).
cv::Mat decode(const std::vector<std::uint8_t>& png, png_uint_32 format, int type) {
  png_image header{};
  header.version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_memory(&header, png.data(), png.size())) << header.message;
  header.format = format;
  cv::Mat out(static_cast<int>(header.height), static_cast<int>(header.width), type);
  EXPECT_TRUE(png_image_finish_read(&header, nullptr, out.data, static_cast<png_int_32>(out.step[0]), nullptr))
      << header.message;
  return out;
}

cv::Mat ramp(int type) {
  cv::Mat image(37, 53, type);  // odd sizes: rows not a multiple of anything
  for (int y = 0; y < image.rows; ++y) {
    auto* row = image.ptr<std::uint8_t>(y);
    for (int x = 0; x < image.cols * image.channels(); ++x) row[x] = static_cast<std::uint8_t>(x * 7 + y * 13);
  }
  return image;
}

TEST(EncodePngTest, AGrayImageDecodesToTheSamePixels) {
  const cv::Mat image = ramp(CV_8UC1);
  const cv::Mat back = decode(encode_png(image), PNG_FORMAT_GRAY, CV_8UC1);
  EXPECT_EQ(cv::norm(image, back, cv::NORM_INF), 0.0);
}

TEST(EncodePngTest, ABgrImageDecodesToTheSameColoursInTheSameOrder) {
  cv::Mat image = ramp(CV_8UC3);
  image.at<cv::Vec3b>(0, 0) = cv::Vec3b(255, 0, 0);  // blue in OpenCV's order
  const cv::Mat rgb = decode(encode_png(image), PNG_FORMAT_RGB, CV_8UC3);
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 255));  // a reader asking for RGB sees blue
  const cv::Mat bgr = decode(encode_png(image), PNG_FORMAT_BGR, CV_8UC3);
  EXPECT_EQ(cv::norm(image, bgr, cv::NORM_INF), 0.0);
}

TEST(EncodePngTest, ARegionOfALargerImageIsEncodedByItsOwnRows) {
  const cv::Mat whole = ramp(CV_8UC1);
  const cv::Mat region = whole(cv::Rect(5, 3, 20, 10));  // row step of the whole image
  const cv::Mat back = decode(encode_png(region), PNG_FORMAT_GRAY, CV_8UC1);
  EXPECT_EQ(cv::norm(region, back, cv::NORM_INF), 0.0);
}

TEST(EncodePngTest, TheSameImageGivesTheSameBytes) {
  EXPECT_EQ(encode_png(ramp(CV_8UC3)), encode_png(ramp(CV_8UC3)));
}

TEST(EncodePngTest, OtherImageTypesAreRefusedByName) {
  EXPECT_THROW(encode_png(cv::Mat(4, 4, CV_16UC1, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW(encode_png(cv::Mat(4, 4, CV_8UC4, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW(encode_png(cv::Mat()), std::invalid_argument);
}

}  // namespace
}  // namespace rcc::executive
