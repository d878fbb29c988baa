// Integer maths for the vision pipeline: square roots, atan2 and sin/cos by
// CORDIC, floor division.  No floating point, no count-leading-zeros
// builtins (the R7000 has no such instruction), same results everywhere.
#pragma once

#include <cstdint>
#include <climits>

namespace hakobu::vision::fx {

constexpr std::int32_t kPiQ12 = 12868;        // pi in 1/4096 rad

// Prefix sums of pixel indices for run statistics without multiplication:
// sum[k] = 0 + 1 + ... + (k-1), sum_sq[k] = 0 + 1 + ... + (k-1)^2, k <= kMax.
struct PrefixSums {
  static constexpr int kMax = 240;   // SegmentBuffers::kMaxWidth
  std::uint32_t sum[kMax + 1];
  std::uint32_t sum_sq[kMax + 1];
  constexpr PrefixSums() : sum(), sum_sq() {
    for (std::uint32_t k = 1; k <= kMax; ++k) {
      sum[k] = sum[k - 1] + (k - 1);
      sum_sq[k] = sum_sq[k - 1] + (k - 1) * (k - 1);
    }
  }
};
inline constexpr PrefixSums kPrefix{};
constexpr std::int32_t kOneQ14 = 16384;

// floor(sqrt(v)).
inline std::uint32_t isqrt64(std::uint64_t v) {
  std::uint64_t res = 0, bit = std::uint64_t{1} << 62;
  while (bit > v) bit >>= 2;
  while (bit != 0) {
    if (v >= res + bit) {
      v -= res + bit;
      res = (res >> 1) + bit;
    } else {
      res >>= 1;
    }
    bit >>= 2;
  }
  return static_cast<std::uint32_t>(res);
}

// floor(a / b) for b > 0.  In 32 bits when both fit (a 64-bit division is
// a library call on the R7000); one division, the remainder by multiplying.
inline std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
  if (a == static_cast<std::int32_t>(a) && b == static_cast<std::int32_t>(b)) {
    const std::int32_t a32 = static_cast<std::int32_t>(a), b32 = static_cast<std::int32_t>(b);
    if (a32 != INT32_MIN) {
      const std::int32_t q = a32 / b32;
      return (q * b32 != a32 && a32 < 0) ? q - 1 : q;
    }
  }
  const std::int64_t q = a / b;
  return (q * b != a && a < 0) ? q - 1 : q;
}
inline std::int32_t floorDiv32(std::int32_t a, std::int32_t b) {
  const std::int32_t q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}

// atan(2^-i) in 1/65536 rad (Q16), i = 0..15.
constexpr std::int32_t kAtanQ16[16] = {51472, 30386, 16055, 8150, 4091, 2047, 1024, 512,
                                       256,   128,   64,    32,   16,   8,    4,    2};

// atan2(y, x) in 1/4096 rad, range (-pi, pi].  Inputs any int32 magnitude.
inline std::int32_t atan2Q12(std::int64_t y, std::int64_t x) {
  if (x == 0 && y == 0) return 0;
  // Scale into +-2^28 so the iterations cannot overflow.
  while (x > (std::int64_t{1} << 28) || x < -(std::int64_t{1} << 28) || y > (std::int64_t{1} << 28) ||
         y < -(std::int64_t{1} << 28)) {
    x /= 2;
    y /= 2;
  }
  // And up to at least 2^26, so small inputs keep their precision.
  while (x < (std::int64_t{1} << 26) && x > -(std::int64_t{1} << 26) && y < (std::int64_t{1} << 26) &&
         y > -(std::int64_t{1} << 26)) {
    x *= 2;
    y *= 2;
  }
  std::int32_t xi = static_cast<std::int32_t>(x), yi = static_cast<std::int32_t>(y);
  std::int32_t base = 0;   // Q16
  if (xi < 0) {            // rotate by pi into the right half-plane
    xi = -xi;
    yi = -yi;
    base = yi <= 0 ? 205887 : -205887;   // +-pi in Q16 (sign chosen so the result is in (-pi, pi])
  }
  std::int32_t z = 0;
  for (int i = 0; i < 16; ++i) {
    const std::int32_t xs = xi >> i, ys = yi >> i;
    if (yi > 0) {
      xi += ys;
      yi -= xs;
      z += kAtanQ16[i];
    } else {
      xi -= ys;
      yi += xs;
      z -= kAtanQ16[i];
    }
  }
  std::int32_t r = z + base;   // Q16
  if (r > 205887) r -= 411775;
  if (r <= -205887) r += 411775;
  return (r + 8) >> 4;
}

// cos and sin of an angle in 1/4096 rad, in 1/16384.
inline void sinCosQ14(std::int32_t angle_q12, std::int32_t& c, std::int32_t& s) {
  std::int32_t z = angle_q12 * 16;   // Q16
  // Reduce to [-pi/2, pi/2].
  while (z > 205887) z -= 411775;
  while (z < -205887) z += 411775;
  bool flip = false;
  if (z > 102944) {
    z -= 205887;
    flip = true;
  } else if (z < -102944) {
    z += 205887;
    flip = true;
  }
  // CORDIC rotation from (K, 0), K = 1/1.6467602 in Q14 (times 2^8 for precision).
  std::int32_t x = 2546995, y = 0;   // 0.6072529 * 2^22
  for (int i = 0; i < 16; ++i) {
    const std::int32_t xs = x >> i, ys = y >> i;
    if (z >= 0) {
      x -= ys;
      y += xs;
      z -= kAtanQ16[i];
    } else {
      x += ys;
      y -= xs;
      z += kAtanQ16[i];
    }
  }
  c = (x + 128) >> 8;
  s = (y + 128) >> 8;
  if (flip) {
    c = -c;
    s = -s;
  }
}

}  // namespace hakobu::vision::fx
