#include "sim/internal/png_writer.h"

#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <csetjmp>
#include <cstring>
#include <vector>

#include "sim/input_error.h"

namespace handloop::sim::internal {
namespace {

void Append(png_structp png, png_bytep data, png_size_t size) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), size);
}

void Flush(png_structp) {}

std::uint32_t LoadBigEndian32(const char* p) {
  const auto* b = reinterpret_cast<const unsigned char*>(p);
  return (std::uint32_t{b[0]} << 24) | (std::uint32_t{b[1]} << 16) | (std::uint32_t{b[2]} << 8) |
         b[3];
}

void StoreBigEndian32(std::uint32_t value, char* p) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<char>(value >> (24 - 8 * i));
}

// Calls bytes(data, n) on the stretches between runs of at least min_run zero bytes
// and zeros(n) on those runs, in order.
template <typename Bytes, typename Zeros>
void SplitZeroRuns(const unsigned char* data, size_t size, size_t min_run, Bytes bytes,
                   Zeros zeros) {
  size_t start = 0, i = 0;  // [start, i) is not yet passed on
  while (i + 8 <= size) {
    std::uint64_t word;
    std::memcpy(&word, data + i, 8);
    if (word != 0) {
      i += 8;
      continue;
    }
    size_t begin = i;  // extend the zero word to the run around it
    while (begin > start && data[begin - 1] == 0) --begin;
    size_t end = i + 8;
    while (end + 8 <= size && (std::memcpy(&word, data + end, 8), word == 0)) end += 8;
    while (end < size && data[end] == 0) ++end;
    if (end - begin >= min_run) {
      if (begin > start) bytes(data + start, begin - start);
      zeros(end - begin);
      start = end;
    }
    i = end;
  }
  if (size > start) bytes(data + start, size - start);
}

// zlib's adler32 and crc32 of data continued from value, faster over zero runs: n
// zero bytes add n * a to Adler-32's b, and multiply the CRC register by x^(8n).
std::uint32_t Adler32(std::uint32_t adler, const unsigned char* data, size_t size) {
  SplitZeroRuns(
      data, size, 64,
      [&adler](const unsigned char* bytes, size_t n) {
        adler = static_cast<std::uint32_t>(adler32_z(adler, bytes, n));
      },
      [&adler](size_t n) {
        constexpr std::uint64_t kBase = 65521;
        const std::uint64_t a = adler & 0xFFFFu, b = adler >> 16;
        adler = static_cast<std::uint32_t>((((b + (n % kBase) * a) % kBase) << 16) | a);
      });
  return adler;
}

std::uint32_t Crc32(std::uint32_t crc, const unsigned char* data, size_t size) {
  SplitZeroRuns(
      data, size, 1024,
      [&crc](const unsigned char* bytes, size_t n) {
        crc = static_cast<std::uint32_t>(crc32_z(crc, bytes, n));
      },
      [&crc](size_t n) {
        crc = ~static_cast<std::uint32_t>(
            crc32_combine_op(~crc, 0, crc32_combine_gen(static_cast<z_off_t>(n))));
      });
  return crc;
}

// Where libpng puts the bytes of a stored (level 0) grey PNG of one size and depth:
// it depends on the sizes alone, never on the pixels, so it is read once from
// libpng's encoding of a blank image and then filled in directly, without libpng's
// and zlib's copies and byte-wise checksums.
struct StoredLayout {
  int rows = -1, cols = -1, type = -1;
  std::string prefix;               // signature, IHDR and whatever precedes the IDATs
  std::string zlib_header;          // 2 bytes
  std::vector<size_t> idat_sizes;   // data bytes of each IDAT chunk
  std::vector<size_t> block_sizes;  // raw bytes of each stored deflate block
  std::string suffix;               // IEND and whatever follows the IDATs
  size_t total = 0;                 // bytes of the whole file
};

// False when libpng's output is not the expected stored stream.
bool ParseStoredLayout(const std::string& png, StoredLayout* layout) {
  size_t at = 8;
  std::string zlib;
  size_t first_idat = 0, after_idat = 0;
  while (at + 12 <= png.size()) {
    const size_t length = LoadBigEndian32(&png[at]);
    if (at + 12 + length > png.size()) return false;
    const bool idat = png.compare(at + 4, 4, "IDAT") == 0;
    if (idat) {
      if (layout->idat_sizes.empty()) first_idat = at;
      if (after_idat != 0 && after_idat != at) return false;  // IDATs must be consecutive
      layout->idat_sizes.push_back(length);
      zlib.append(png, at + 8, length);
      after_idat = at + 12 + length;
    }
    at += 12 + length;
  }
  if (at != png.size() || layout->idat_sizes.empty() || zlib.size() < 6) return false;
  layout->prefix = png.substr(0, first_idat);
  layout->suffix = png.substr(after_idat);
  layout->zlib_header = zlib.substr(0, 2);
  size_t z = 2;
  for (bool final = false; !final;) {
    if (z + 5 > zlib.size()) return false;
    const auto header = static_cast<unsigned char>(zlib[z]);
    if ((header & ~1u) != 0) return false;  // stored blocks only
    final = (header & 1u) != 0;
    const size_t length = static_cast<unsigned char>(zlib[z + 1]) |
                          (static_cast<size_t>(static_cast<unsigned char>(zlib[z + 2])) << 8);
    layout->block_sizes.push_back(length);
    z += 5 + length;
  }
  layout->total = png.size();
  return z + 4 == zlib.size();
}

// Writes a zlib stream into the IDAT chunks' data, chunk after chunk.
class IdatWriter {
 public:
  IdatWriter(const StoredLayout& layout, char* out) : layout_(layout), out_(out) {
    at_ = layout.prefix.size() + 8;
    left_ = layout.idat_sizes[0];
  }
  void Put(const void* data, size_t size) {
    const char* bytes = static_cast<const char*>(data);
    while (size > 0) {
      if (left_ == 0) {
        ++chunk_;   // the sizes add up (FindStoredLayout): there is one
        at_ += 12;  // this chunk's CRC, the next one's length and type
        left_ = layout_.idat_sizes[chunk_];
      }
      const size_t n = std::min(size, left_);
      std::memcpy(out_ + at_, bytes, n);
      at_ += n;
      left_ -= n;
      bytes += n;
      size -= n;
    }
  }
  bool Full() const { return left_ == 0 && chunk_ + 1 == layout_.idat_sizes.size(); }

 private:
  const StoredLayout& layout_;
  char* out_;
  size_t at_ = 0, left_ = 0, chunk_ = 0;
};

// The layout for image's size and type, from the last few this thread encoded.
const StoredLayout* FindStoredLayout(const cv::Mat& image) {
  thread_local std::vector<StoredLayout> layouts;
  for (const StoredLayout& layout : layouts) {
    if (layout.rows == image.rows && layout.cols == image.cols && layout.type == image.type()) {
      return &layout;
    }
  }
  StoredLayout layout;
  if (!ParseStoredLayout(EncodePngThroughLibpng(cv::Mat::zeros(image.size(), image.type()), 0),
                         &layout)) {
    return nullptr;
  }
  // The stream must fill the chunks exactly, and hold every row with its filter byte.
  size_t stream = 2 + 4, raw = 0, chunks = 0;
  for (const size_t block : layout.block_sizes) {
    stream += 5 + block;
    raw += block;
  }
  for (const size_t chunk : layout.idat_sizes) chunks += chunk;
  if (stream != chunks || raw != image.rows * (1 + image.cols * image.elemSize())) return nullptr;
  layout.rows = image.rows;
  layout.cols = image.cols;
  layout.type = image.type();
  if (layouts.size() >= 4) layouts.erase(layouts.begin());
  layouts.push_back(std::move(layout));
  return &layouts.back();
}

// libpng's level 0 bytes of a grey image: rows with filter byte 0 (none), 16-bit
// samples big-endian, in stored deflate blocks.
bool EncodeStoredGrey(const cv::Mat& image, const StoredLayout& layout, std::string* png) {
  const size_t row_bytes = image.cols * image.elemSize();
  std::string& out = *png;
  out.resize(layout.total);  // every byte is written below: a reused buffer is not cleared
  std::memcpy(out.data(), layout.prefix.data(), layout.prefix.size());
  IdatWriter idat(layout, out.data());
  idat.Put(layout.zlib_header.data(), 2);
  std::vector<unsigned char> row(row_bytes + 1);
  std::uint32_t adler = 1;
  size_t block = 0, block_left = 0;
  const auto put_raw = [&](const unsigned char* data, size_t size) {
    adler = Adler32(adler, data, size);
    while (size > 0) {
      if (block_left == 0) {
        if (block == layout.block_sizes.size()) return false;
        const size_t length = layout.block_sizes[block++];
        const unsigned char header[5] = {
            static_cast<unsigned char>(block == layout.block_sizes.size() ? 1 : 0),
            static_cast<unsigned char>(length), static_cast<unsigned char>(length >> 8),
            static_cast<unsigned char>(~length), static_cast<unsigned char>(~length >> 8)};
        idat.Put(header, 5);
        block_left = length;
      }
      const size_t n = std::min(size, block_left);
      idat.Put(data, n);
      block_left -= n;
      data += n;
      size -= n;
    }
    return true;
  };
  const bool sixteen = image.depth() == CV_16U;
  for (int y = 0; y < image.rows; ++y) {
    const unsigned char* pixels = image.ptr<unsigned char>(y);
    row[0] = 0;
    if (sixteen) {
      for (size_t i = 0; i < row_bytes; i += 2) {
        row[1 + i] = pixels[i + 1];
        row[2 + i] = pixels[i];
      }
    } else {
      std::memcpy(row.data() + 1, pixels, row_bytes);
    }
    if (!put_raw(row.data(), row.size())) return false;
  }
  if (block != layout.block_sizes.size() || block_left != 0) return false;
  char trailer[4];
  StoreBigEndian32(adler, trailer);
  idat.Put(trailer, 4);
  if (!idat.Full()) return false;
  size_t at = layout.prefix.size();
  for (const size_t length : layout.idat_sizes) {
    StoreBigEndian32(static_cast<std::uint32_t>(length), &out[at]);
    std::memcpy(&out[at + 4], "IDAT", 4);
    const auto* chunk = reinterpret_cast<const unsigned char*>(&out[at + 4]);
    StoreBigEndian32(Crc32(0, chunk, length + 4), &out[at + 8 + length]);
    at += 12 + length;
  }
  std::memcpy(&out[at], layout.suffix.data(), layout.suffix.size());
  return at + layout.suffix.size() == out.size();
}

}  // namespace

std::string EncodePng(const cv::Mat& image, int compression_level) {
  std::string png;
  EncodePng(image, compression_level, &png);
  return png;
}

void EncodePng(const cv::Mat& image, int compression_level, std::string* png) {
  if (compression_level <= 0 && (image.type() == CV_8UC1 || image.type() == CV_16UC1) &&
      !image.empty()) {
    const StoredLayout* layout = FindStoredLayout(image);
    if (layout != nullptr && EncodeStoredGrey(image, *layout, png)) return;
  }
  *png = EncodePngThroughLibpng(image, compression_level);
}

std::string EncodePngThroughLibpng(const cv::Mat& image, int compression_level) {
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
