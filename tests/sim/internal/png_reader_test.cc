#include "sim/internal/png_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <png.h>

#include <csetjmp>
#include <stdexcept>
#include <vector>

#include "sim/input_error.h"
#include "sim/internal/png_writer.h"

namespace handloop::sim::internal {
namespace {

using ::testing::HasSubstr;

std::string MessageOf(const std::string& bytes,
                      const std::function<void(const PngHeader&)>& check = {}) {
  try {
    DecodeGreyPng(bytes, "frame.png", check);
  } catch (const InputError& error) {
    return error.what();
  }
  return "(accepted)";
}

// A grey PNG of `bits` per pixel (1-16), interlaced or not, through libpng itself:
// kinds our writer does not make. Pixel (x, y) is (x + 3 y) mod 2^bits.
std::string GreyPngWithLibpng(int width, int height, int bits, bool interlaced) {
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) throw std::runtime_error("libpng failed in the test");
  png_set_write_fn(
      png, &out,
      [](png_structp p, png_bytep data, png_size_t size) {
        static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<char*>(data), size);
      },
      nullptr);
  png_set_IHDR(png, info, width, height, bits, PNG_COLOR_TYPE_GRAY,
               interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (bits < 8) png_set_packing(png);  // rows given one byte per pixel
  if (bits == 16) png_set_swap(png);
  const int bytes_per_pixel = bits == 16 ? 2 : 1;
  std::vector<std::vector<png_byte>> rows(height, std::vector<png_byte>(width * bytes_per_pixel));
  std::vector<png_bytep> pointers;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const int value = (x + 3 * y) % (1 << bits);
      if (bits == 16) {
        rows[y][2 * x] = static_cast<png_byte>(value & 0xFF);
        rows[y][2 * x + 1] = static_cast<png_byte>(value >> 8);
      } else {
        rows[y][x] = static_cast<png_byte>(value);
      }
    }
    pointers.push_back(rows[y].data());
  }
  png_write_image(png, pointers.data());
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return out;
}

TEST(PngReaderTest, DecodesWhatTheWriterWritesExactly) {
  cv::Mat depth(24, 32, CV_16UC1), labels(24, 32, CV_8UC1);
  cv::randu(depth, 0, 65535);
  cv::randu(labels, 0, 255);
  for (const int level : {0, 6}) {
    const cv::Mat depth_back = DecodeGreyPng(EncodePng(depth, level), "depth.png");
    const cv::Mat labels_back = DecodeGreyPng(EncodePng(labels, level), "labels.png");
    ASSERT_EQ(depth_back.type(), CV_16UC1);
    ASSERT_EQ(labels_back.type(), CV_8UC1);
    EXPECT_EQ(cv::norm(depth_back, depth, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(labels_back, labels, cv::NORM_INF), 0.0);
  }
}

TEST(PngReaderTest, ExpandsLowBitDepthsAndDeinterlaces) {
  for (const int bits : {1, 4, 8, 16}) {
    for (const bool interlaced : {false, true}) {
      const cv::Mat image = DecodeGreyPng(GreyPngWithLibpng(13, 9, bits, interlaced), "g.png");
      ASSERT_EQ(image.type(), bits == 16 ? CV_16UC1 : CV_8UC1) << bits;
      ASSERT_EQ(image.size(), cv::Size(13, 9));
      // libpng's expansion scales low depths to 8 bits (value * 255 / (2^bits - 1)).
      const int scale = bits < 8 ? 255 / ((1 << bits) - 1) : 1;
      for (int y = 0; y < 9; ++y) {
        for (int x = 0; x < 13; ++x) {
          const int expected = (x + 3 * y) % (1 << bits) * scale;
          const int value =
              bits == 16 ? image.at<std::uint16_t>(y, x) : image.at<std::uint8_t>(y, x);
          ASSERT_EQ(value, expected) << bits << " " << interlaced << " " << x << "," << y;
        }
      }
    }
  }
}

TEST(PngReaderTest, RefusesColourCorruptAndTruncatedFilesNamingThem) {
  const cv::Mat colour(8, 8, CV_8UC3, cv::Scalar(1, 2, 3));
  EXPECT_THAT(MessageOf(EncodePng(colour, 0)), HasSubstr("frame.png: not a grey PNG (3 channels)"));
  EXPECT_THAT(MessageOf("not a png at all"), HasSubstr("frame.png: not a PNG file"));
  EXPECT_THAT(MessageOf(""), HasSubstr("frame.png: not a PNG file"));
  const std::string good = EncodePng(cv::Mat(16, 16, CV_16UC1, cv::Scalar(500)), 6);
  for (const size_t keep : {size_t{12}, size_t{40}, good.size() / 2, good.size() - 13}) {
    EXPECT_THAT(MessageOf(good.substr(0, keep)), HasSubstr("frame.png: not a readable PNG"))
        << keep;
  }
  std::string flipped = good;
  flipped[good.size() / 2] = static_cast<char>(flipped[good.size() / 2] ^ 0x5A);
  EXPECT_THAT(MessageOf(flipped), HasSubstr("frame.png: not a readable PNG"));
}

// The caller's check sees the header before any pixel is read and its error passes
// through unchanged; a header past 16384 pixels a side is refused by libpng's limit.
TEST(PngReaderTest, TheHeaderCheckRunsFirst) {
  const std::string png = EncodePng(cv::Mat(6, 10, CV_16UC1, cv::Scalar(7)), 0);
  PngHeader seen;
  DecodeGreyPng(png, "x.png", [&](const PngHeader& header) { seen = header; });
  EXPECT_EQ(seen.width, 10);
  EXPECT_EQ(seen.height, 6);
  EXPECT_EQ(seen.bit_depth, 16);
  EXPECT_EQ(seen.channels, 1);
  EXPECT_THROW(DecodeGreyPng(png, "x.png", [](const PngHeader&) { throw std::logic_error("no"); }),
               std::logic_error);
  EXPECT_THAT(MessageOf(GreyPngWithLibpng(20000, 1, 8, false)), HasSubstr("not a readable PNG"));
}

}  // namespace
}  // namespace handloop::sim::internal
