#pragma once
// Reads typed values off a fuzzer's byte string (what runs out reads as 0), and a scratch folder
// for the targets whose readers take a path.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace irk::fuzz {

class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  /// A raw double: every bit pattern, NaN, Inf, subnormal and huge values included.
  double raw() {
    std::uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits = (bits << 8) | byte();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  /// Mostly moderate values, sometimes raw ones: a byte picks which.
  double number(double scale = 1.0) {
    const std::uint8_t kind = byte();
    if (kind < 200) return scale * (static_cast<double>(static_cast<std::int16_t>(byte() << 8 | byte())) / 16384.0);
    return raw();
  }
  int range(int lo, int hi) { return lo + static_cast<int>(byte() % static_cast<unsigned>(hi - lo + 1)); }
  std::string rest() {
    std::string s(reinterpret_cast<const char*>(data_ + pos_), size_ - pos_);
    pos_ = size_;
    return s;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// A private scratch folder (under /dev/shm when there is one), made once per process.
std::string scratchDir();
/// Writes `text` to `path` whole. Aborts on failure (a broken harness is not a finding).
void writeFile(const std::string& path, const std::string& text);

}  // namespace irk::fuzz
