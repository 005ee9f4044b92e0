// PNG reading with libpng, and the file side of writing (the encoder is png_encode.cpp).
//
// libpng reports errors by longjmp. Every function here that calls libpng after a setjmp keeps
// only trivially destructible locals, so the jump skips no destructor; buffers are owned by the
// caller and the jump is turned into a PngError that names the file. Separate calls share no
// state, so threads may read and write different files at once.
//
// Writing: the encoded bytes go to "<path>.tmp-<pid>-<n>", which is flushed, closed and checked,
// and only then renamed over `path`; on any failure the temporary is removed.
//
// Reading expands palette, low-depth grey, tRNS and grey to RGBA8; 16-bit samples keep their high
// byte (as Pillow does). Before any pixel buffer exists, IHDR width * height is checked against
// max_pixels, and the raw (filtered, uncompressed) size it implies against what the file could
// hold: deflate expands at most 1032:1, so a small file declaring a huge image is refused instead
// of costing a huge allocation. Ancillary chunks other than tRNS are skipped unread (text is
// read_png_text's, in png_text.cpp).
#include "image/png.hpp"

#include "io/atomic_file.hpp"
#include "image/png_encode.hpp"

#include <cerrno>
#include <atomic>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <system_error>

#include <png.h>
#include <unistd.h>

namespace cardan::image {
namespace {

// Error state shared with the libpng callbacks; plain data so that a longjmp may cross it.
struct Io {
  std::FILE* file = nullptr;
  char message[256] = {0};
  std::jmp_buf jump;
};

// libpng error callback: keep the message, jump back to the setjmp in the caller.
[[noreturn]] void on_error(png_structp png, png_const_charp message) {
  Io* io = static_cast<Io*>(png_get_error_ptr(png));
  if (io->message[0] == 0) std::snprintf(io->message, sizeof io->message, "%s", message);
  std::longjmp(io->jump, 1);
}

// libpng warning callback: warnings (e.g. a bad CRC in an ancillary chunk) are not fatal.
void on_warning(png_structp, png_const_charp) {}

// Reads exactly `size` bytes or fails with a message saying the file is truncated.
void read_bytes(png_structp png, png_bytep data, png_size_t size) {
  Io* io = static_cast<Io*>(png_get_io_ptr(png));
  if (std::fread(data, 1, size, io->file) != size) {
    std::snprintf(io->message, sizeof io->message, "%s",
                  std::ferror(io->file) ? "read error" : "file is truncated");
    png_error(png, io->message);
  }
}

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

// An open PNG being read: the file, the libpng structures and the decoded header.
struct Reader {
  Io io;
  png_structp png = nullptr;
  png_infop info = nullptr;
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, color_type = 0, interlace = 0;

  ~Reader() {
    if (png != nullptr) png_destroy_read_struct(&png, info != nullptr ? &info : nullptr, nullptr);
    if (io.file != nullptr) std::fclose(io.file);
  }
};

// Opens `path`, checks the signature and reads IHDR; returns false with reader.io.message set.
bool open_and_read_header(Reader& r, const std::filesystem::path& path) {
  r.io.file = std::fopen(path.c_str(), "rb");
  if (r.io.file == nullptr) {
    std::snprintf(r.io.message, sizeof r.io.message, "cannot open: %s", std::strerror(errno));
    return false;
  }
  unsigned char signature[8];
  std::size_t got = std::fread(signature, 1, sizeof signature, r.io.file);
  if (got < sizeof signature && std::ferror(r.io.file)) {
    std::snprintf(r.io.message, sizeof r.io.message, "cannot read: %s", std::strerror(errno));
    return false;
  }
  if (got < sizeof signature || png_sig_cmp(signature, 0, sizeof signature) != 0) {
    std::snprintf(r.io.message, sizeof r.io.message, "%s",
                  got == 0 ? "file is empty, not a PNG" : "not a PNG file (bad signature)");
    return false;
  }
  r.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &r.io, on_error, on_warning);
  if (r.png == nullptr) {
    std::snprintf(r.io.message, sizeof r.io.message, "libpng could not start");
    return false;
  }
  r.info = png_create_info_struct(r.png);
  if (r.info == nullptr) {
    std::snprintf(r.io.message, sizeof r.io.message, "libpng could not start");
    return false;
  }
  if (setjmp(r.io.jump)) return false;
  png_set_read_fn(r.png, &r.io, read_bytes);
  png_set_sig_bytes(r.png, sizeof signature);
  // Skip every ancillary chunk but tRNS unread: none changes the pixels these transforms give,
  // and libpng would allocate a text chunk's declared length (up to 2 GiB) before reading it.
  png_set_keep_unknown_chunks(r.png, PNG_HANDLE_CHUNK_NEVER, nullptr, -1);
  png_read_info(r.png, r.info);
  png_get_IHDR(r.png, r.info, &r.width, &r.height, &r.bit_depth, &r.color_type, &r.interlace,
               nullptr, nullptr);
  return true;
}

// Throws unless the declared size is within max_pixels and within what the file's bytes can
// decompress to (checked before allocating anything).
void check_size(const Reader& r, const std::filesystem::path& path, std::uint64_t max_pixels) {
  const std::string size = std::to_string(r.width) + "x" + std::to_string(r.height);
  std::uint64_t pixels = std::uint64_t(r.width) * std::uint64_t(r.height);
  if (r.width == 0 || r.height == 0 || pixels > max_pixels) {
    throw PngError("cannot read PNG " + quoted(path) + ": image is " + size +
                   " pixels, above the limit of " + std::to_string(max_pixels) + " pixels");
  }
  const int channels = png_get_channels(r.png, r.info);
  const std::uint64_t row_bits = std::uint64_t(r.width) * channels * r.bit_depth;
  const std::uint64_t raw_bytes = std::uint64_t(r.height) * (1 + (row_bits + 7) / 8);
  std::error_code ec;
  const std::uint64_t file_bytes = std::filesystem::file_size(path, ec);
  constexpr std::uint64_t kMaxDeflateRatio = 1032, kSlack = 1 << 16;
  if (!ec && raw_bytes > kMaxDeflateRatio * file_bytes + kSlack) {
    throw PngError("cannot read PNG " + quoted(path) + ": it declares " + size + " pixels (" +
                   std::to_string(raw_bytes) + " bytes of image data), more than its " +
                   std::to_string(file_bytes) + " bytes can hold: truncated or corrupt");
  }
}

// Sets the transforms to RGBA8 and checks that libpng agrees on the row size.
bool set_rgba8_transforms(Reader& r, png_size_t& rowbytes) {
  if (setjmp(r.io.jump)) return false;
  if (r.color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(r.png);
  if (r.color_type == PNG_COLOR_TYPE_GRAY && r.bit_depth < 8) png_set_expand_gray_1_2_4_to_8(r.png);
  if (png_get_valid(r.png, r.info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(r.png);
  if (r.bit_depth == 16) png_set_strip_16(r.png);
  if (r.color_type == PNG_COLOR_TYPE_GRAY || r.color_type == PNG_COLOR_TYPE_GRAY_ALPHA)
    png_set_gray_to_rgb(r.png);
  if ((r.color_type & PNG_COLOR_MASK_ALPHA) == 0) png_set_filler(r.png, 0xff, PNG_FILLER_AFTER);
  png_set_interlace_handling(r.png);
  png_read_update_info(r.png, r.info);
  rowbytes = png_get_rowbytes(r.png, r.info);
  return true;
}

// Sets the transforms for 16-bit (or expanded 8-bit) grey samples.
bool set_gray_transforms(Reader& r, png_size_t& rowbytes) {
  if (setjmp(r.io.jump)) return false;
  if (r.bit_depth < 8) png_set_expand_gray_1_2_4_to_8(r.png);
  png_set_interlace_handling(r.png);
  png_read_update_info(r.png, r.info);
  rowbytes = png_get_rowbytes(r.png, r.info);
  return true;
}

// Decodes all rows into the caller's row pointers and reads the file to its end.
bool read_rows(Reader& r, png_bytep* rows) {
  if (setjmp(r.io.jump)) return false;
  png_read_image(r.png, rows);
  png_read_end(r.png, nullptr);
  return true;
}

[[noreturn]] void fail_read(const Reader& r, const std::filesystem::path& path) {
  throw PngError("cannot read PNG " + quoted(path) + ": " + r.io.message);
}

}  // namespace

Rgba8 read_png(const std::filesystem::path& path, std::uint64_t max_pixels, PngFormat& format) {
  Reader r;
  if (!open_and_read_header(r, path)) fail_read(r, path);
  check_size(r, path, max_pixels);
  format.bit_depth = r.bit_depth;
  format.color_type = r.color_type;
  format.interlaced = r.interlace != PNG_INTERLACE_NONE;
  png_size_t rowbytes = 0;
  if (!set_rgba8_transforms(r, rowbytes)) fail_read(r, path);
  if (rowbytes != png_size_t(r.width) * 4) {
    throw PngError("cannot read PNG " + quoted(path) + ": unexpected row size after conversion");
  }
  Rgba8 image;
  image.width = int(r.width);
  image.height = int(r.height);
  image.pixels.resize(rowbytes * r.height);
  std::vector<png_bytep> rows(r.height);
  for (png_uint_32 y = 0; y < r.height; ++y) rows[y] = image.pixels.data() + y * rowbytes;
  if (!read_rows(r, rows.data())) fail_read(r, path);
  return image;
}

Rgba8 read_png(const std::filesystem::path& path, std::uint64_t max_pixels) {
  PngFormat format;
  return read_png(path, max_pixels, format);
}

Gray16 read_png_gray16(const std::filesystem::path& path, std::uint64_t max_pixels) {
  Reader r;
  if (!open_and_read_header(r, path)) fail_read(r, path);
  if (r.color_type != PNG_COLOR_TYPE_GRAY) {
    throw PngError("cannot read PNG " + quoted(path) + " as grey: it has colour type " +
                   std::to_string(r.color_type));
  }
  check_size(r, path, max_pixels);
  png_size_t rowbytes = 0;
  if (!set_gray_transforms(r, rowbytes)) fail_read(r, path);
  const png_size_t bytes_per_sample = r.bit_depth == 16 ? 2 : 1;
  if (rowbytes != png_size_t(r.width) * bytes_per_sample) {
    throw PngError("cannot read PNG " + quoted(path) + ": unexpected row size after conversion");
  }
  std::vector<std::uint8_t> raw(rowbytes * r.height);
  std::vector<png_bytep> rows(r.height);
  for (png_uint_32 y = 0; y < r.height; ++y) rows[y] = raw.data() + y * rowbytes;
  if (!read_rows(r, rows.data())) fail_read(r, path);
  Gray16 image;
  image.width = int(r.width);
  image.height = int(r.height);
  image.pixels.resize(std::size_t(r.width) * r.height);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    image.pixels[i] = bytes_per_sample == 2 ? std::uint16_t(raw[2 * i] << 8 | raw[2 * i + 1])
                                            : std::uint16_t(raw[i]);
  }
  return image;
}

void write_png(const std::filesystem::path& path, const Rgba8& image, const PngOptions& options) {
  const auto fail = [&](const std::string& why) -> void {
    throw PngError("cannot write PNG " + quoted(path) + ": " + why);
  };
  std::vector<std::uint8_t> bytes;
  try {
    bytes = detail::encode_png(image, options, detail::kDefaultRowFilter);
  } catch (const PngError& e) {
    fail(e.what());
  }

  try {
    io::write_file_atomically(path, bytes);
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

Rgba8 rgba8_from_bottom_up(int width, int height, const std::uint8_t* pixels) {
  Rgba8 image;
  image.width = width;
  image.height = height;
  const std::size_t row = std::size_t(width) * 4;
  image.pixels.resize(row * std::size_t(height));
  for (int y = 0; y < height; ++y) {
    std::memcpy(image.pixels.data() + std::size_t(y) * row,
                pixels + std::size_t(height - 1 - y) * row, row);
  }
  return image;
}

}  // namespace cardan::image
