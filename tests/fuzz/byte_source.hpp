#pragma once
// Numbers from fuzzer bytes (tests/fuzz): one tag byte, then its payload.
//   tag <  128: raw double, the next 8 bytes (little endian): any bit pattern, NaN and inf too;
//   tag < 224: a dyadic number int16 * 2^(tag - 128 - 48), |x| from 2^-48 to 2^62: the "usual"
//              magnitudes, so that mutations mostly stay in the physical range;
//   tag >= 224: a special value (kSpecials): 0, +-1, the extremes of double.
// Past the end every number is 0 and every byte 0. tests/fuzz/make_seeds.py writes this format.
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace kirchhoff::fuzz {

class ByteSource {
 public:
  ByteSource(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  bool empty() const { return pos_ >= size_; }

  double number() {
    if (empty()) return 0;
    const std::uint8_t tag = byte();
    if (tag < 128) {
      std::uint64_t bits = 0;  // (an 8-byte array here trips GCC's stringop-overflow under ASan)
      for (int shift = 0; shift < 64; shift += 8) bits |= std::uint64_t{byte()} << shift;
      return std::bit_cast<double>(bits);
    }
    if (tag < 224) {
      const auto lo = static_cast<std::uint16_t>(byte());
      const auto hi = static_cast<std::uint16_t>(byte());
      const auto mantissa = static_cast<std::int16_t>(static_cast<std::uint16_t>(lo | (hi << 8)));
      return std::ldexp(static_cast<double>(mantissa), static_cast<int>(tag) - 128 - 48);
    }
    constexpr double kSpecials[] = {0.0, 1.0, -1.0, 0.5, -0.5, 2.0, 1e-300, -1e-300, 1e300, -1e300,
                                    std::numeric_limits<double>::min(),
                                    std::numeric_limits<double>::denorm_min(),
                                    std::numeric_limits<double>::max(),
                                    -std::numeric_limits<double>::max(),
                                    std::numeric_limits<double>::epsilon(),
                                    1 - std::numeric_limits<double>::epsilon() / 2,
                                    -1 + std::numeric_limits<double>::epsilon() / 2,
                                    1e6, 1e-6, 3.141592653589793, -3.141592653589793,
                                    std::numeric_limits<double>::infinity(),
                                    std::numeric_limits<double>::quiet_NaN(), 100.0, -100.0,
                                    1e15, -1e15, 0.25, 10.0, -10.0, 1e-12, -1e-12};
    static_assert(sizeof kSpecials / sizeof kSpecials[0] == 32);
    return kSpecials[tag - 224];
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace kirchhoff::fuzz
