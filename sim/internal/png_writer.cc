#include "sim/internal/png_writer.h"

#include <png.h>

#include <csetjmp>

#include "sim/input_error.h"

namespace handloop::sim::internal {
namespace {

void Append(png_structp png, png_bytep data, png_size_t size) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), size);
}

void Flush(png_structp) {}

}  // namespace

std::string EncodePng(const cv::Mat& image, int compression_level) {
  if (image.type() != CV_8UC1 && image.type() != CV_16UC1 && image.type() != CV_8UC3) {
    throw InputError("PNG writer: only 8- and 16-bit grey and 8-bit colour images");
  }
  std::string out;
  out.reserve(image.total() * image.elemSize() + 1024);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_write_struct(&png, &info);
    throw InputError("PNG writer: out of memory");
  }
  // libpng reports errors by longjmp: nothing with a destructor may live between here
  // and the end of the encoding except `out`, declared before.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw InputError("PNG writer: libpng failed");
  }
  png_set_write_fn(png, &out, Append, Flush);
  const int bits = image.depth() == CV_16U ? 16 : 8;
  const bool colour = image.channels() == 3;
  png_set_IHDR(png, info, image.cols, image.rows, bits,
               colour ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  const int level = std::max(0, std::min(9, compression_level));
  png_set_filter(png, PNG_FILTER_TYPE_BASE, level == 0 ? PNG_FILTER_NONE : PNG_FILTER_UP);
  png_set_compression_level(png, level);
  png_set_compression_strategy(png, level == 0 ? 0 /* Z_DEFAULT_STRATEGY */ : 3 /* Z_RLE */);
  png_write_info(png, info);
  if (bits == 16) png_set_swap(png);  // PNG is big-endian; the Mat is little-endian
  if (colour) png_set_bgr(png);
  for (int row = 0; row < image.rows; ++row) {
    png_write_row(png, const_cast<png_bytep>(image.ptr<png_byte>(row)));
  }
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace handloop::sim::internal
