// Image headers read by hand, bounds-checked at every byte: PNG's IHDR, the first TIFF
// (or BigTIFF) directory, and the text header of PNM and PFM.
#include "image_header.hpp"

#include <cctype>
#include <limits>

#include "read_bytes.hpp"

namespace kinsweep::sensor_io_detail {

namespace {

// Unsigned integers of `n` bytes at `at`, in the file's byte order; false past the end.
struct Reader {
  std::string_view bytes;
  bool little = true;

  bool get(std::uint64_t at, int n, std::uint64_t& out) const {
    if (at > bytes.size() || std::uint64_t(n) > bytes.size() - at) return false;
    out = 0;
    for (int i = 0; i < n; ++i) {
      const std::uint64_t b = static_cast<unsigned char>(bytes[at + (little ? n - 1 - i : i)]);
      out = (out << 8) | b;
    }
    return true;
  }
};

ImageHeader png(const std::string& path, std::string_view bytes) {
  const Reader r{bytes, false};
  std::uint64_t w = 0, h = 0;
  if (bytes.size() < 24 || bytes.substr(12, 4) != "IHDR" || !r.get(16, 4, w) || !r.get(20, 4, h))
    fail(path, "image header", "a PNG file without its IHDR chunk");
  return {"PNG", w, h};
}

ImageHeader tiff(const std::string& path, std::string_view bytes) {
  Reader r{bytes, bytes[0] == 'I'};
  std::uint64_t magic = 0;
  r.get(2, 2, magic);
  const bool big = magic == 43;
  // Classic: 4-byte directory offset, 2-byte entry count, 12-byte entries (4-byte
  // counts and values). BigTIFF: 8-byte offset, 8-byte count, 20-byte entries.
  const int offset_size = big ? 8 : 4, count_size = big ? 8 : 2, entry_size = big ? 20 : 12;
  std::uint64_t ifd = 0, n = 0;
  if (big) {
    std::uint64_t size = 0;
    if (!r.get(4, 2, size) || size != 8) fail(path, "image header", "a BigTIFF file whose offsets are not 8 bytes");
  }
  if (!r.get(big ? 8 : 4, offset_size, ifd) || !r.get(ifd, count_size, n) ||
      n > (bytes.size() - ifd - count_size) / entry_size)
    fail(path, "image header", "the first TIFF directory lies outside the file");
  constexpr std::uint64_t kAbsent = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t width = kAbsent, height = kAbsent, samples = 1, rows_per_strip = kAbsent;
  std::uint64_t tile_width = kAbsent, tile_length = kAbsent;
  for (std::uint64_t e = 0; e < n; ++e) {
    const std::uint64_t at = ifd + count_size + e * entry_size;
    std::uint64_t tag = 0, type = 0, count = 0, value = 0;
    r.get(at, 2, tag);
    r.get(at + 2, 2, type);
    r.get(at + 4, count_size == 2 ? 4 : 8, count);
    const std::uint64_t value_at = at + (big ? 12 : 8);
    // The tags read here hold one SHORT, LONG or (BigTIFF) LONG8, left-justified in the
    // value field.
    if (count != 1) continue;
    if (type == 3) r.get(value_at, 2, value);
    else if (type == 4) r.get(value_at, 4, value);
    else if (type == 16 && big) r.get(value_at, 8, value);
    else continue;
    if (tag == 256) width = value;
    else if (tag == 257) height = value;
    else if (tag == 277) samples = value;
    else if (tag == 278) rows_per_strip = value;
    else if (tag == 322) tile_width = value;
    else if (tag == 323) tile_length = value;
  }
  if (width == kAbsent || height == kAbsent)
    fail(path, "image header", "the first TIFF directory has no ImageWidth or ImageLength");
  if (samples != 1)
    fail(path, "image type", std::to_string(samples) + " samples per pixel; a depth image has one");
  // Tile edges are multiples of 16, so a tile never needs to reach 16 past the image;
  // a strip never needs more rows than the image (2^32 - 1 is the "one strip" default).
  if ((tile_width != kAbsent && tile_width >= width + 16) || (tile_length != kAbsent && tile_length >= height + 16))
    fail(path, "image header", "TIFF tiles larger than the image");
  if (rows_per_strip != kAbsent && rows_per_strip != 0xFFFFFFFFu && rows_per_strip > height)
    fail(path, "image header",
         "TIFF strips of " + std::to_string(rows_per_strip) + " rows in an image of " + std::to_string(height));
  return {"TIFF", width, height};
}

// PNM (P1-P6) and PFM (Pf, PF): the magic, then width and height as decimal text,
// separated by whitespace and (PNM only) '#' comments.
ImageHeader text_header(const std::string& path, std::string_view bytes, bool pfm) {
  std::size_t i = 2;
  std::uint64_t dims[2] = {0, 0};
  for (std::uint64_t& d : dims) {
    for (;;) {
      while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
      if (pfm || i >= bytes.size() || bytes[i] != '#') break;
      while (i < bytes.size() && bytes[i] != '\n' && bytes[i] != '\r') ++i;
    }
    const std::size_t start = i;
    while (i < bytes.size() && std::isdigit(static_cast<unsigned char>(bytes[i])) && i - start < 10)
      d = d * 10 + std::uint64_t(bytes[i++] - '0');
    if (i == start || (i < bytes.size() && std::isdigit(static_cast<unsigned char>(bytes[i]))))
      fail(path, "image header", std::string(pfm ? "a PFM" : "a PNM") + " header without a width and height");
  }
  return {pfm ? "PFM" : "PNM", dims[0], dims[1]};
}

}  // namespace

ImageHeader read_image_header(const std::string& path, std::string_view bytes) {
  if (bytes.size() >= 8 && bytes.substr(0, 8) == std::string_view("\x89PNG\r\n\x1a\n", 8)) return png(path, bytes);
  if (bytes.size() >= 8 && (bytes.substr(0, 4) == std::string_view("II*\0", 4) ||
                            bytes.substr(0, 4) == std::string_view("MM\0*", 4) ||
                            bytes.substr(0, 4) == std::string_view("II+\0", 4) ||
                            bytes.substr(0, 4) == std::string_view("MM\0+", 4)))
    return tiff(path, bytes);
  if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '6') return text_header(path, bytes, false);
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == 'f' || bytes[1] == 'F')) return text_header(path, bytes, true);
  fail(path, "image", "not a PNG, TIFF, PGM or PFM file (the formats depth images come in)");
}

}  // namespace kinsweep::sensor_io_detail
