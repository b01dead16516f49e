// adrc/sim/shortest_double.hpp — the shortest decimal form of a double that parses back to it.
//
// to_chars_shortest(first, last, v) writes exactly what std::to_chars(first, last, v) writes:
// the fewest significant digits d1…dn such that d1.d2…dn × 10^E rounds back to v (round to
// nearest, ties to even), closest to v among those, printed in fixed notation when that is not
// longer than scientific notation ("0.001", "1.5", "2e-07", "-3.25e+120"). It is only a faster
// way to get the same characters: the CSV writer formats 1.2 million numbers per paper figure,
// and libstdc++ 12's std::to_chars spends ≈ 500 instructions on each (callgrind).
//
// The digits come from Ryu (U. Adams, "Ryū: fast float-to-string conversion", PLDI 2018):
// the binary value m2·2^e2 and its rounding interval's ends are multiplied by a 125-bit power
// of 5 (detail/pow5_tables.hpp, generated exactly by scripts/gen_pow5_tables.py) to give
// decimal vr, vp, vm; digits are removed while vp and vm still differ, with the exact
// trailing-zero bookkeeping for values whose interval ends are themselves short decimals.
// Cases outside the fast path — zero's sign aside, non-finite values and integers of more than
// 15 digits in fixed notation — are handed to std::to_chars itself.
//
// tests/shortest_double_test.cpp checks the output character by character against
// std::to_chars on random bit patterns over every exponent, on the recorded signals' ranges,
// and on the hard cases (powers of 2 and 10, subnormals, interval ends that are decimals).
#pragma once

#include <charconv>
#include <cstdint>
#include <cstring>

#include "adrc/sim/detail/pow5_tables.hpp"

namespace adrc::sim {

namespace ryu {

/// ⌈log2 5^e⌉ (exact for 0 ≤ e ≤ 3528); 1 for e = 0.
inline int pow5_bits(int e) { return static_cast<int>((static_cast<std::uint32_t>(e) * 1217359u) >> 19) + 1; }
/// ⌊log10 2^e⌋ for 0 ≤ e ≤ 1650.
inline int log10_pow2(int e) { return static_cast<int>((static_cast<std::uint32_t>(e) * 78913u) >> 18); }
/// ⌊log10 5^e⌋ for 0 ≤ e ≤ 2620.
inline int log10_pow5(int e) { return static_cast<int>((static_cast<std::uint32_t>(e) * 732923u) >> 20); }

inline bool multiple_of_pow5(std::uint64_t v, int p) {
  int count = 0;
  while (v % 5 == 0) {
    v /= 5;
    ++count;
  }
  return count >= p;
}
inline bool multiple_of_pow2(std::uint64_t v, int p) { return (v & ((std::uint64_t(1) << p) - 1)) == 0; }

/// ⌊m · mul / 2^j⌋ for a 125-bit mul ({low, high}) and 64 < j.
inline std::uint64_t mul_shift(std::uint64_t m, const std::uint64_t* mul, int j) {
  __extension__ typedef unsigned __int128 u128;  // GCC and Clang on 64-bit targets
  const u128 b0 = static_cast<u128>(m) * mul[0];
  const u128 b2 = static_cast<u128>(m) * mul[1];
  return static_cast<std::uint64_t>(((b0 >> 64) + b2) >> (j - 64));
}

/// The shortest decimal digits of a positive finite double: value = digits × 10^exponent.
struct Decimal {
  std::uint64_t digits;
  int exponent;
};

inline Decimal shortest_decimal(std::uint64_t ieee_mantissa, int ieee_exponent) {
  constexpr int kMantissaBits = 52, kBias = 1023, kPow5Bits = 125;
  int e2;
  std::uint64_t m2;
  if (ieee_exponent == 0) {  // subnormal
    e2 = 1 - kBias - kMantissaBits - 2;
    m2 = ieee_mantissa;
  } else {
    e2 = ieee_exponent - kBias - kMantissaBits - 2;
    m2 = (std::uint64_t(1) << kMantissaBits) | ieee_mantissa;
  }
  const bool accept_bounds = (m2 & 1) == 0;  // ties to even: an even mantissa owns its interval's ends
  // The value is mv·2^e2; its rounding interval is [mm, mp]·2^e2 (narrower below a power of 2).
  const std::uint64_t mv = 4 * m2;
  const std::uint64_t mm_shift = (ieee_mantissa != 0 || ieee_exponent <= 1) ? 1 : 0;

  std::uint64_t vr, vp, vm;
  int e10;
  bool vm_trailing_zeros = false, vr_trailing_zeros = false;
  if (e2 >= 0) {
    const int q = log10_pow2(e2) - (e2 > 3 ? 1 : 0);
    e10 = q;
    const int k = kPow5Bits + pow5_bits(q) - 1;
    const int i = -e2 + q + k;
    const std::uint64_t* mul = kPow5Inv[q];
    vr = mul_shift(4 * m2, mul, i);
    vp = mul_shift(4 * m2 + 2, mul, i);
    vm = mul_shift(4 * m2 - 1 - mm_shift, mul, i);
    if (q <= 21) {
      // Only here can an interval end be an exact decimal with q trailing zeros.
      if (mv % 5 == 0)
        vr_trailing_zeros = multiple_of_pow5(mv, q);
      else if (accept_bounds)
        vm_trailing_zeros = multiple_of_pow5(mv - 1 - mm_shift, q);
      else
        vp -= multiple_of_pow5(mv + 2, q) ? 1 : 0;
    }
  } else {
    const int q = log10_pow5(-e2) - (-e2 > 1 ? 1 : 0);
    e10 = q + e2;
    const int i = -e2 - q;
    const int k = pow5_bits(i) - kPow5Bits;
    const int j = q - k;
    const std::uint64_t* mul = kPow5[i];
    vr = mul_shift(4 * m2, mul, j);
    vp = mul_shift(4 * m2 + 2, mul, j);
    vm = mul_shift(4 * m2 - 1 - mm_shift, mul, j);
    if (q <= 1) {
      vr_trailing_zeros = true;  // mv has at least q trailing 0 bits
      if (accept_bounds)
        vm_trailing_zeros = mm_shift == 1;
      else
        --vp;
    } else if (q < 63) {
      vr_trailing_zeros = multiple_of_pow2(mv, q);
    }
  }

  // Remove digits while the interval still holds a shorter decimal.
  int removed = 0;
  std::uint64_t output;
  if (vm_trailing_zeros || vr_trailing_zeros) {
    int last_removed = 0;
    while (vp / 10 > vm / 10) {
      vm_trailing_zeros &= vm % 10 == 0;
      vr_trailing_zeros &= last_removed == 0;
      last_removed = static_cast<int>(vr % 10);
      vr /= 10;
      vp /= 10;
      vm /= 10;
      ++removed;
    }
    if (vm_trailing_zeros) {
      while (vm % 10 == 0) {
        vr_trailing_zeros &= last_removed == 0;
        last_removed = static_cast<int>(vr % 10);
        vr /= 10;
        vp /= 10;
        vm /= 10;
        ++removed;
      }
    }
    if (vr_trailing_zeros && last_removed == 5 && vr % 2 == 0) last_removed = 4;  // exact tie: even
    output = vr + (((vr == vm && (!accept_bounds || !vm_trailing_zeros)) || last_removed >= 5) ? 1 : 0);
  } else {
    // The common case: no interval end is a short decimal.
    bool round_up = false;
    if (vp / 100 > vm / 100) {
      round_up = vr % 100 >= 50;
      vr /= 100;
      vp /= 100;
      vm /= 100;
      removed += 2;
    }
    while (vp / 10 > vm / 10) {
      round_up = vr % 10 >= 5;
      vr /= 10;
      vp /= 10;
      vm /= 10;
      ++removed;
    }
    output = vr + ((vr == vm || round_up) ? 1 : 0);
  }
  return {output, e10 + removed};
}

/// The number of decimal digits of v < 10^17 (the digits of a double never exceed 17).
inline int decimal_length(std::uint64_t v) {
  if (v >= 10000000000000000u) return 17;
  if (v >= 1000000000000000u) return 16;
  if (v >= 100000000000000u) return 15;
  if (v >= 10000000000000u) return 14;
  if (v >= 1000000000000u) return 13;
  if (v >= 100000000000u) return 12;
  if (v >= 10000000000u) return 11;
  if (v >= 1000000000u) return 10;
  if (v >= 100000000u) return 9;
  if (v >= 10000000u) return 8;
  if (v >= 1000000u) return 7;
  if (v >= 100000u) return 6;
  if (v >= 10000u) return 5;
  if (v >= 1000u) return 4;
  if (v >= 100u) return 3;
  if (v >= 10u) return 2;
  return 1;
}

inline constexpr char kDigitPairs[201] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

/// Writes the n decimal digits of v (exactly n: v < 10^n, no leading zeros) to out[0..n).
inline void write_digits(char* out, std::uint64_t v, int n) {
  char* p = out + n;
  // Eight digits at a time, the rest in 32-bit arithmetic (cheaper than 64-bit division).
  while (v >= 100000000u) {
    const auto c = static_cast<std::uint32_t>(v % 100000000u);
    v /= 100000000u;
    const std::uint32_t hi = c / 10000, lo = c % 10000;  // two independent halves
    std::memcpy(p - 2, kDigitPairs + 2 * (lo % 100), 2);
    std::memcpy(p - 4, kDigitPairs + 2 * (lo / 100), 2);
    std::memcpy(p - 6, kDigitPairs + 2 * (hi % 100), 2);
    std::memcpy(p - 8, kDigitPairs + 2 * (hi / 100), 2);
    p -= 8;
  }
  auto w = static_cast<std::uint32_t>(v);
  while (w >= 100) {
    p -= 2;
    std::memcpy(p, kDigitPairs + 2 * (w % 100), 2);
    w /= 100;
  }
  if (w >= 10) {
    p -= 2;
    std::memcpy(p, kDigitPairs + 2 * w, 2);
  } else {
    *--p = static_cast<char>('0' + w);
  }
}

/// Writes v < 100 as two digits, with a leading zero.
inline void write_two_digits(char* out, int v) { std::memcpy(out, kDigitPairs + 2 * v, 2); }

}  // namespace ryu

/// Writes the same characters as std::to_chars(first, last, v) (see the header comment) and
/// returns the same result; [first, last) should hold 24 characters, which every double fits.
inline std::to_chars_result to_chars_shortest(char* first, char* last, double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  const bool negative = (bits >> 63) != 0;
  const int ieee_exponent = static_cast<int>((bits >> 52) & 0x7ff);
  const std::uint64_t ieee_mantissa = bits & ((std::uint64_t(1) << 52) - 1);
  if (ieee_exponent == 0x7ff || last - first < 24) return std::to_chars(first, last, v);
  char* p = first;
  if (negative) *p++ = '-';
  if (ieee_exponent == 0 && ieee_mantissa == 0) {
    *p++ = '0';
    return {p, std::errc{}};
  }
  const ryu::Decimal d = ryu::shortest_decimal(ieee_mantissa, ieee_exponent);
  const int n = ryu::decimal_length(d.digits);
  const int sci_exp = d.exponent + n - 1;  // v = d1.d2…dn × 10^sci_exp
  const int abs_exp = sci_exp < 0 ? -sci_exp : sci_exp;
  const int sci_len = n + (n > 1 ? 1 : 0) + 2 + (abs_exp >= 100 ? 3 : 2);
  const int fixed_len = d.exponent >= 0 ? n + d.exponent : sci_exp >= 0 ? n + 1 : n + 1 - sci_exp;
  if (fixed_len <= sci_len) {
    if (d.exponent >= 0) {
      // An integer: digits then zeros. Beyond 15 digits the library's own rule decides.
      if (n + d.exponent > 15) return std::to_chars(first, last, v);
      ryu::write_digits(p, d.digits, n);
      std::memset(p + n, '0', static_cast<std::size_t>(d.exponent));
      return {p + n + d.exponent, std::errc{}};
    }
    if (sci_exp >= 0) {  // ddd.ddd
      const int int_digits = sci_exp + 1;
      ryu::write_digits(p + 1, d.digits, n);  // then move the integer part one place left
      std::memmove(p, p + 1, static_cast<std::size_t>(int_digits));
      p[int_digits] = '.';
      return {p + n + 1, std::errc{}};
    }
    // 0.000ddd
    const int zeros = -sci_exp - 1;
    p[0] = '0';
    p[1] = '.';
    std::memset(p + 2, '0', static_cast<std::size_t>(zeros));
    ryu::write_digits(p + 2 + zeros, d.digits, n);
    return {p + 2 + zeros + n, std::errc{}};
  }
  // d.ddde±XX
  ryu::write_digits(p + 1, d.digits, n);
  p[0] = p[1];
  if (n > 1) {
    p[1] = '.';
    p += n + 1;
  } else {
    p += 1;
  }
  *p++ = 'e';
  *p++ = sci_exp < 0 ? '-' : '+';
  if (abs_exp >= 100) {
    *p++ = static_cast<char>('0' + abs_exp / 100);
    ryu::write_two_digits(p, abs_exp % 100);
  } else {
    ryu::write_two_digits(p, abs_exp);
  }
  return {p + 2, std::errc{}};
}

}  // namespace adrc::sim
