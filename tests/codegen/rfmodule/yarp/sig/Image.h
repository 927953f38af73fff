#pragma once
// Stand-in (see ../../README.md): yarp::sig::ImageOf<T> with YARP's row layout: rows padded to 8 bytes.
#include <cstddef>
#include <vector>

namespace yarp::sig {
struct PixelRgb {
  unsigned char r = 0, g = 0, b = 0;
};
using PixelMono = unsigned char;

template <class T>
class ImageOf {
 public:
  void resize(std::size_t w, std::size_t h) {
    w_ = w;
    h_ = h;
    row_ = (w * sizeof(T) + 7) / 8 * 8;
    data_.assign(row_ * h, 0);
  }
  std::size_t width() const { return w_; }
  std::size_t height() const { return h_; }
  std::size_t getRowSize() const { return row_; }
  unsigned char* getRawImage() const { return const_cast<unsigned char*>(data_.data()); }
  unsigned char* getRow(std::size_t r) { return data_.data() + r * row_; }

 private:
  std::size_t w_ = 0, h_ = 0, row_ = 0;
  std::vector<unsigned char> data_;
};
}  // namespace yarp::sig
