// PNG encoding of the camera images an observation carries (libpng's simplified write API).
//
// Contract: encode_png(image) is the PNG file of an 8-bit image with 1 channel (gray) or 3
// (OpenCV's BGR order, written as such so that a decoder sees the same colours); its pixels decode
// back exactly (PNG is lossless). Any other image type, or libpng failing, throws
// std::invalid_argument / std::runtime_error naming the cause. Deterministic: the same image
// gives the same bytes.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace rcc::executive {

std::vector<std::uint8_t> encode_png(const cv::Mat& image);

}  // namespace rcc::executive
