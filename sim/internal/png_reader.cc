#include "sim/internal/png_reader.h"

#include <png.h>

#include <algorithm>
#include <csetjmp>
#include <cstring>
#include <vector>

#include "sim/input_error.h"

namespace handloop::sim::internal {
namespace {

constexpr std::size_t kSignatureBytes = 8;

// Reads from a byte string; running past its end is libpng's error, not a crash.
struct Source {
  const std::string* bytes;
  std::size_t position;
};

void Read(png_structp png, png_bytep data, png_size_t size) {
  auto* source = static_cast<Source*>(png_get_io_ptr(png));
  if (source->bytes->size() - source->position < size) png_error(png, "truncated");
  std::memcpy(data, source->bytes->data() + source->position, size);
  source->position += size;
}

// libpng's message goes into the InputError; its warnings (unknown chunks and the
// like) are not errors.
void Error(png_structp png, png_const_charp message) {
  auto* text = static_cast<std::string*>(png_get_error_ptr(png));
  *text = message;
  png_longjmp(png, 1);
}
void Warning(png_structp, png_const_charp) {}

}  // namespace

cv::Mat DecodeGreyPng(const std::string& bytes, const std::string& name,
                      const std::function<void(const PngHeader&)>& check_header) {
  if (bytes.size() < kSignatureBytes ||
      png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, kSignatureBytes) != 0) {
    throw InputError(name + ": not a PNG file");
  }
  // Everything with a destructor lives outside the setjmp region: a longjmp skips
  // destructors. The header check may throw, so it runs outside it too.
  std::string message;
  Source source{&bytes, kSignatureBytes};
  PngHeader header;
  cv::Mat image;
  std::vector<png_bytep> rows;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &message, Error, Warning);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(name + ": out of memory decoding the PNG");
  }
  const auto fail = [&](const std::string& what) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(name + ": " + what);
  };
  if (setjmp(png_jmpbuf(png))) fail("not a readable PNG (" + message + ")");
  png_set_read_fn(png, &source, Read);
  png_set_sig_bytes(png, kSignatureBytes);
  // Bounds before libpng allocates anything from the header (the default allows
  // 1e6 x 1e6); depth frames are far smaller.
  png_set_user_limits(png, 1 << 14, 1 << 14);
  png_read_info(png, info);
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, colour_type = 0, interlace = 0;
  png_get_IHDR(png, info, &width, &height, &bit_depth, &colour_type, &interlace, nullptr, nullptr);
  header.width = static_cast<int>(width);
  header.height = static_cast<int>(height);
  header.bit_depth = bit_depth;
  header.channels = colour_type == PNG_COLOR_TYPE_PALETTE ? 3 : png_get_channels(png, info);
  if (check_header) {
    try {
      check_header(header);
    } catch (...) {
      png_destroy_read_struct(&png, &info, nullptr);
      throw;
    }
  }
  if (colour_type != PNG_COLOR_TYPE_GRAY) {
    fail("not a grey PNG (" + std::to_string(header.channels) + " channels)");
  }
  if (bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (bit_depth == 16) png_set_swap(png);  // PNG is big-endian; the Mat is little-endian
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  image.create(header.height, header.width, bit_depth == 16 ? CV_16UC1 : CV_8UC1);
  rows.resize(static_cast<std::size_t>(header.height));
  for (int row = 0; row < header.height; ++row) rows[row] = image.ptr<png_byte>(row);
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

}  // namespace handloop::sim::internal
