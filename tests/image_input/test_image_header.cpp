#include <catch2/catch.hpp>

#include <cstring>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "cgpip/image_input/image_header.hpp"
#include "cgpip/image_input/read_image.hpp"
#include "support/temp_dir.hpp"

using namespace cgpip::image_input;
namespace fs = std::filesystem;

namespace {

std::vector<unsigned char> encoded(const std::string& ext, const cv::Mat& image, std::vector<int> params = {}) {
  std::vector<unsigned char> bytes;
  REQUIRE(cv::imencode(ext, image, bytes, params));
  return bytes;
}

cv::Mat test_image(cv::Size size, int type) {
  cv::Mat m(size, type);
  cv::randu(m, 0, type == CV_16UC1 ? 65535 : 255);
  return m;
}

void write_bytes(const fs::path& file, const std::vector<unsigned char>& bytes) {
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// A PNG whose header declares width x height and whose one IDAT chunk is empty: a few dozen bytes.
std::vector<unsigned char> png_declaring(std::uint32_t width, std::uint32_t height) {
  std::vector<unsigned char> png = encoded(".png", cv::Mat(1, 1, CV_8UC1, cv::Scalar(0)));
  for (int i = 0; i < 4; ++i) {
    png[16 + i] = static_cast<unsigned char>(width >> (24 - 8 * i));
    png[20 + i] = static_cast<unsigned char>(height >> (24 - 8 * i));
  }
  return png;
}

// An uncompressed little-endian TIFF of one strip, written here rather than by OpenCV, whose writer sets no
// Orientation: the directory's entries as given (tag, type, count, value), with StripOffsets (273) pointed at the
// pixels, which follow the directory.
struct TiffEntry {
  std::uint16_t tag, type;
  std::uint32_t count, value;
};
std::vector<unsigned char> tiff_of(std::vector<TiffEntry> entries, std::size_t pixel_bytes) {
  std::vector<unsigned char> out = {'I', 'I', 42, 0, 8, 0, 0, 0};
  const auto put16 = [&](std::uint32_t v) { out.push_back(v & 0xff), out.push_back((v >> 8) & 0xff); };
  const auto put32 = [&](std::uint32_t v) { put16(v & 0xffff), put16(v >> 16); };
  put16(static_cast<std::uint32_t>(entries.size()));
  const auto pixels_at = static_cast<std::uint32_t>(8 + 2 + 12 * entries.size() + 4);
  for (const TiffEntry& e : entries) {
    put16(e.tag), put16(e.type), put32(e.count);
    const std::uint32_t v = e.tag == 273 ? pixels_at : e.value;
    if (e.type == 3)
      put16(v), put16(0);
    else
      put32(v);
  }
  put32(0);
  for (std::size_t i = 0; i < pixel_bytes; ++i) out.push_back(static_cast<unsigned char>(i * 7 % 251));
  return out;
}
std::vector<unsigned char> oriented_tiff(int width, int height, int bits, int samples, int orientation) {
  const auto w = static_cast<std::uint32_t>(width), h = static_cast<std::uint32_t>(height);
  const std::uint32_t bytes = w * h * static_cast<std::uint32_t>(bits * samples / 8);
  return tiff_of({{256, 3, 1, w},
                  {257, 3, 1, h},
                  {258, 3, 1, static_cast<std::uint32_t>(bits)},
                  {259, 3, 1, 1},
                  {262, 3, 1, samples == 3 ? 2u : 1u},
                  {273, 4, 1, 0},
                  {274, 3, 1, static_cast<std::uint32_t>(orientation)},
                  {277, 3, 1, static_cast<std::uint32_t>(samples)},
                  {278, 3, 1, h},
                  {279, 4, 1, bytes}},
                 bytes);
}

}  // namespace

TEST_CASE("a TIFF stored transposed (Orientation 5 to 8) reads as OpenCV turns it: height x width") {
  // fuzz_image_header found it: OpenCV decodes such a TIFF upright, whatever the flags and depth.
  for (const auto& [bits, samples] : {std::pair{8, 1}, std::pair{16, 1}, std::pair{8, 3}}) {
    for (int orientation = 1; orientation <= 9; ++orientation) {
      INFO(bits << " bits, " << samples << " samples, orientation " << orientation);
      const std::vector<unsigned char> file = oriented_tiff(24, 16, bits, samples, orientation);
      const std::optional<ImageHeader> h = read_image_header(file);
      REQUIRE(h);
      const bool transposed = orientation >= 5 && orientation <= 8;
      CHECK(h->width == (transposed ? 16u : 24u));
      CHECK(h->pixels == 24u * 16u);
      for (const int flags :
           {int{cv::IMREAD_UNCHANGED}, cv::IMREAD_GRAYSCALE | cv::IMREAD_ANYDEPTH, int{cv::IMREAD_COLOR}}) {
        const cv::Mat decoded = decode_image(file, flags);
        CHECK(static_cast<std::uint32_t>(decoded.cols) == h->width);
        CHECK(static_cast<std::uint32_t>(decoded.rows) == h->height);
      }
    }
  }
  // An Orientation named twice, or not as one SHORT, is refused, as the size is.
  std::vector<unsigned char> twice = oriented_tiff(24, 16, 8, 1, 6);
  REQUIRE(twice[8 + 2 + 12 * 7] == 0x15);  // the entry after Orientation: SamplesPerPixel (277 = 0x115)
  twice[8 + 2 + 12 * 7] = 0x12;            // now a second Orientation (274 = 0x112)
  CHECK_FALSE(read_image_header(twice));
  std::vector<unsigned char> as_long = oriented_tiff(24, 16, 8, 1, 6);
  as_long[8 + 2 + 12 * 6 + 2] = 4;  // Orientation's type: LONG
  CHECK_FALSE(read_image_header(as_long));
}

TEST_CASE("the header's size is the decoded size, in every format and layout cgpip reads") {
  struct Case {
    std::string ext;
    cv::Size size;
    int type;
    std::vector<int> params;
    ImageFormat format;
  };
  const std::vector<Case> cases = {
      {".png", {37, 21}, CV_8UC3, {}, ImageFormat::png},
      {".png", {5, 300}, CV_16UC1, {}, ImageFormat::png},
      {".jpg", {64, 48}, CV_8UC3, {}, ImageFormat::jpeg},
      {".jpg", {33, 17}, CV_8UC1, {cv::IMWRITE_JPEG_PROGRESSIVE, 1}, ImageFormat::jpeg},
      {".jpg", {1000, 3}, CV_8UC3, {cv::IMWRITE_JPEG_OPTIMIZE, 1}, ImageFormat::jpeg},
      {".bmp", {13, 7}, CV_8UC3, {}, ImageFormat::bmp},
      {".bmp", {9, 40}, CV_8UC1, {}, ImageFormat::bmp},
      {".tiff", {41, 23}, CV_8UC3, {}, ImageFormat::tiff},
      {".tiff", {70000, 1}, CV_16UC1, {}, ImageFormat::tiff},  // a width that needs a LONG
  };
  for (const Case& c : cases) {
    INFO(c.ext << " " << c.size << " type " << c.type);
    const std::vector<unsigned char> bytes = encoded(c.ext, test_image(c.size, c.type), c.params);
    const auto h = read_image_header(bytes);
    REQUIRE(h);
    const cv::Mat decoded = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
    CHECK(h->format == c.format);
    CHECK(h->width == static_cast<std::uint32_t>(decoded.cols));
    CHECK(h->height == static_cast<std::uint32_t>(decoded.rows));
    CHECK(h->pages == 1);
    CHECK(h->pixels == decoded.total());
  }
}

TEST_CASE("a multi-page TIFF's pages are counted and their pixels summed") {
  cgpip::test::TempDir tmp("header");
  const std::vector<cv::Mat> pages = {test_image({20, 10}, CV_8UC1), test_image({20, 10}, CV_8UC1),
                                      test_image({7, 3}, CV_8UC1)};
  const fs::path file = tmp.path() / "pages.tiff";
  REQUIRE(cv::imwritemulti(file.string(), pages));
  const std::vector<unsigned char> bytes = read_image_bytes(file);
  const auto h = read_image_header(bytes);
  REQUIRE(h);
  CHECK(h->pages == 3);
  CHECK(h->width == 20);
  CHECK(h->height == 10);
  CHECK(h->pixels == 200 + 200 + 21);
}

TEST_CASE("a header cut anywhere, or a file of another kind, reads as nothing or as the true size: never another") {
  std::vector<std::vector<unsigned char>> files = {
      encoded(".png", test_image({30, 20}, CV_8UC3)), encoded(".jpg", test_image({30, 20}, CV_8UC3)),
      encoded(".bmp", test_image({30, 20}, CV_8UC3)), encoded(".tiff", test_image({30, 20}, CV_8UC3))};
  for (const auto& file : files) {
    for (std::size_t n = 0; n <= file.size(); n += (n < 300 ? 1 : 97)) {
      const std::span<const unsigned char> cut(file.data(), n);
      const auto h = read_image_header(cut);
      INFO("format " << static_cast<int>(file[0]) << ", first " << n << " of " << file.size() << " bytes");
      if (h) CHECK((h->width == 30 && h->height == 20));
    }
  }
  for (const std::string text : {"", "P6\n30 20\n255\n", "GIF89a", "RIFF....WEBPVP8 ", "\x89PNG\r\n\x1a\n"}) {
    const std::vector<unsigned char> bytes(text.begin(), text.end());
    CHECK_FALSE(read_image_header(bytes));
  }
}

TEST_CASE("a file that declares more pixels than an image may have is refused before it is decoded") {
  cgpip::test::TempDir tmp("bomb");
  // 9000 x 9000 declared in 70 bytes; OpenCV would allocate 81 million pixels to decode it.
  const fs::path bomb = tmp.path() / "bomb.png";
  write_bytes(bomb, png_declaring(9000, 9000));
  CHECK(fs::file_size(bomb) < 100);
  CHECK_THROWS_MATCHES(read_image_file(bomb, cv::IMREAD_UNCHANGED), ImageFileError,
                       Catch::Matchers::Message("its PNG header declares 9000x9000, more than the 33554432 pixels an "
                                                "image may have"));
  // At the limit itself the header passes (the decode then fails on the missing data, but no sooner).
  const auto at_limit = png_declaring(1 << 13, 1 << 12);
  CHECK(checked_image_header(at_limit).pixels == kMaxImagePixels);
  CHECK_THROWS_AS(checked_image_header(png_declaring((1 << 13) + 1, 1 << 12)), ImageFileError);

  // A TIFF chain that points back at its own directory has no end: it is read as more pages than allowed.
  std::vector<unsigned char> tiff = encoded(".tiff", test_image({4, 4}, CV_8UC1));
  REQUIRE(tiff[0] == 'I');
  const std::uint32_t first = tiff[4] | tiff[5] << 8 | tiff[6] << 16 | tiff[7] << 24;
  const std::uint32_t entries = tiff[first] | tiff[first + 1] << 8;
  const std::size_t next = first + 2 + 12 * entries;
  for (int i = 0; i < 4; ++i) tiff[next + i] = static_cast<unsigned char>(first >> (8 * i));
  const auto looped = read_image_header(tiff);
  REQUIRE(looped);
  CHECK(looped->pages == kMaxPagesRead + 1);
  CHECK_THROWS_WITH(checked_image_header(tiff), Catch::Contains("more than 64 pages"));

  // A directory that names the width twice: OpenCV decodes one of them (fuzz_image_header found a file where it was
  // not the one read here), so it is refused.
  std::vector<unsigned char> twice = encoded(".tiff", test_image({24, 16}, CV_8UC1));
  const std::uint32_t dir = twice[4] | twice[5] << 8 | twice[6] << 16 | twice[7] << 24;
  bool renamed = false;
  for (std::uint32_t e = 0; e < static_cast<std::uint32_t>(twice[dir] | twice[dir + 1] << 8) && !renamed; ++e) {
    unsigned char* entry = twice.data() + dir + 2 + 12 * e;
    if ((entry[0] | entry[1] << 8) == 258) entry[0] = 0, entry[1] = 1, renamed = true;  // BitsPerSample -> ImageWidth
  }
  REQUIRE(renamed);
  CHECK_FALSE(read_image_header(twice));

  CHECK_THROWS_WITH(read_image_file(tmp.path() / "none.png", cv::IMREAD_UNCHANGED), "file does not exist");
  CHECK_THROWS_WITH(read_image_file(tmp.path(), cv::IMREAD_UNCHANGED), "not a regular file");
  write_bytes(tmp.path() / "text.png", {'h', 'e', 'l', 'l', 'o'});
  CHECK_THROWS_WITH(read_image_file(tmp.path() / "text.png", cv::IMREAD_UNCHANGED),
                    Catch::Contains("not a PNG, JPEG, BMP or TIFF image"));
}

TEST_CASE("a file within the limits decodes as OpenCV decodes it") {
  cgpip::test::TempDir tmp("decode");
  const cv::Mat image = test_image({31, 17}, CV_8UC3);
  const fs::path file = tmp.path() / "a.png";
  REQUIRE(cv::imwrite(file.string(), image));
  const cv::Mat read = read_image_file(file, cv::IMREAD_UNCHANGED);
  REQUIRE(read.size() == image.size());
  CHECK(cv::norm(read, image, cv::NORM_INF) == 0);
  CHECK(read_image_file(file, cv::IMREAD_GRAYSCALE).channels() == 1);
}
