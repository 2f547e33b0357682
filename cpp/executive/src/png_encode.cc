// PNG encoding (see png_encode.h).
#include "rcc/executive/png_encode.h"

#include <png.h>

#include <stdexcept>
#include <string>

namespace rcc::executive {

std::vector<std::uint8_t> encode_png(const cv::Mat& image) {
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3) || image.empty()) {
    throw std::invalid_argument("encode_png: needs a non-empty 8-bit image of 1 or 3 channels, got type " +
                                std::to_string(image.type()) + " of " + std::to_string(image.cols) + "x" +
                                std::to_string(image.rows));
  }
  png_image header{};
  header.version = PNG_IMAGE_VERSION;
  header.width = static_cast<png_uint_32>(image.cols);
  header.height = static_cast<png_uint_32>(image.rows);
  header.format = image.channels() == 1 ? PNG_FORMAT_GRAY : PNG_FORMAT_BGR;
  const auto stride = static_cast<png_int_32>(image.step[0]);
  // One pass: the buffer holds the largest PNG this image can give (libpng's bound), so the
  // compression runs once (a size query first would compress the image twice).
  png_alloc_size_t size = PNG_IMAGE_PNG_SIZE_MAX(header);
  std::vector<std::uint8_t> png(size);
  if (!png_image_write_to_memory(&header, png.data(), &size, 0, image.data, stride, nullptr)) {
    throw std::runtime_error(std::string("encode_png: libpng: ") + header.message);
  }
  png.resize(size);
  return png;
}

}  // namespace rcc::executive
