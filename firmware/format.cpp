// SPDX-License-Identifier: BSD-2-Clause
#include "format.hpp"

#include <bit>

namespace format {
namespace {

// An unsigned integer in base 10^9 limbs, least significant first, big enough
// for the exact decimal value of any double scaled to an integer: at most
// 2^53 * 5^1074 (767 digits, 86 limbs).
class Decimal {
 public:
  explicit Decimal(std::uint64_t value) {
    do {
      limb_[size_++] = static_cast<std::uint32_t>(value % kBase);
      value /= kBase;
    } while (value != 0);
  }

  void multiply(std::uint32_t factor) {
    std::uint64_t carry = 0;
    for (int i = 0; i < size_; ++i) {
      const std::uint64_t t = std::uint64_t{limb_[i]} * factor + carry;
      limb_[i] = static_cast<std::uint32_t>(t % kBase);
      carry = t / kBase;
    }
    for (; carry != 0; carry /= kBase) {
      limb_[size_++] = static_cast<std::uint32_t>(carry % kBase);
    }
  }

  // Multiplies by base^exponent, in factors that keep a limb product < 2^64.
  void multiply_power(std::uint32_t base, int exponent, std::uint32_t base_to_chunk, int chunk) {
    for (; exponent >= chunk; exponent -= chunk) {
      multiply(base_to_chunk);
    }
    for (; exponent > 0; --exponent) {
      multiply(base);
    }
  }

  // Number of decimal digits.
  int digits() const {
    int n = 9 * (size_ - 1);
    for (std::uint32_t top = limb_[size_ - 1]; top != 0; top /= 10) {
      ++n;
    }
    return n;
  }

  // Decimal digit `i`, counted from the most significant (i = 0).
  int digit(int i) const {
    const int from_bottom = digits() - 1 - i;
    std::uint32_t limb = limb_[from_bottom / 9];
    for (int k = from_bottom % 9; k > 0; --k) {
      limb /= 10;
    }
    return static_cast<int>(limb % 10);
  }

  // True if any digit after the first `count` is non-zero.
  bool nonzero_after(int count) const {
    const int n = digits();
    for (int i = count; i < n; ++i) {
      if (digit(i) != 0) {
        return true;
      }
    }
    return false;
  }

 private:
  static constexpr std::uint32_t kBase = 1000000000;
  std::array<std::uint32_t, 86> limb_{};
  int size_ = 0;
};

constexpr int kPrecision = 17;

}  // namespace

std::array<char, kIntegerChars> integer(std::int64_t value) {
  std::array<char, kIntegerChars> text{};
  std::uint64_t magnitude = value < 0 ? 0 - static_cast<std::uint64_t>(value) : static_cast<std::uint64_t>(value);
  std::array<char, kIntegerChars> reversed{};
  int n = 0;
  do {
    reversed[n++] = static_cast<char>('0' + magnitude % 10);
    magnitude /= 10;
  } while (magnitude != 0);
  char* out = text.data();
  if (value < 0) {
    *out++ = '-';
  }
  while (n > 0) {
    *out++ = reversed[--n];
  }
  return text;
}

namespace {

// The first kPrecision significant digits of mantissa * 2^binary_exponent
// (exact, then rounded to nearest, ties to even), without trailing zeros:
// digits[0..count), the first of them at 10^exponent.
struct Significant {
  std::array<char, kPrecision> digits{};
  int count = 0;
  int exponent = 0;
};

Significant significant_digits(std::uint64_t mantissa, int binary_exponent) {
  // |value| = exact * 10^decimal_shift, with `exact` an integer:
  // m * 2^-k = m * 5^k * 10^-k.
  Decimal exact(mantissa);
  int decimal_shift = 0;
  if (binary_exponent >= 0) {
    exact.multiply_power(2, binary_exponent, 1u << 30, 30);
  } else {
    exact.multiply_power(5, -binary_exponent, 1220703125u, 13);  // 5^13
    decimal_shift = binary_exponent;
  }
  Significant r;
  const int total = exact.digits();
  r.count = total < kPrecision ? total : kPrecision;
  for (int i = 0; i < r.count; ++i) {
    r.digits[i] = static_cast<char>('0' + exact.digit(i));
  }
  r.exponent = total - 1 + decimal_shift;  // of the first digit
  if (total > kPrecision) {
    const int next = exact.digit(kPrecision);
    const bool odd = (r.digits[kPrecision - 1] - '0') % 2 != 0;
    if (next > 5 || (next == 5 && (odd || exact.nonzero_after(kPrecision + 1)))) {
      int i = kPrecision - 1;
      for (; i >= 0 && r.digits[i] == '9'; --i) {
        r.digits[i] = '0';
      }
      if (i >= 0) {
        ++r.digits[i];
      } else {  // 99...9 rounded up to 10...0
        r.digits[0] = '1';
        ++r.exponent;
      }
    }
  }
  while (r.count > 1 && r.digits[r.count - 1] == '0') {
    --r.count;
  }
  return r;
}

void put(char*& out, const char* s) {
  while (*s != '\0') {
    *out++ = *s++;
  }
}

// %g's layout of the digits: scientific notation if the exponent is < -4 or
// >= the precision, else fixed.
void write_g(const Significant& d, char*& out) {
  const int count = d.count, exponent = d.exponent;
  if (exponent < -4 || exponent >= kPrecision) {
    *out++ = d.digits[0];
    if (count > 1) {
      *out++ = '.';
      for (int i = 1; i < count; ++i) {
        *out++ = d.digits[i];
      }
    }
    *out++ = 'e';
    *out++ = exponent < 0 ? '-' : '+';
    const int magnitude = exponent < 0 ? -exponent : exponent;
    if (magnitude < 10) {
      *out++ = '0';
    }
    put(out, integer(magnitude).data());
  } else if (exponent >= 0) {
    for (int i = 0; i <= exponent; ++i) {
      *out++ = i < count ? d.digits[i] : '0';
    }
    if (count > exponent + 1) {
      *out++ = '.';
      for (int i = exponent + 1; i < count; ++i) {
        *out++ = d.digits[i];
      }
    }
  } else {
    put(out, "0.");
    for (int i = -1; i > exponent; --i) {
      *out++ = '0';
    }
    for (int i = 0; i < count; ++i) {
      *out++ = d.digits[i];
    }
  }
}

}  // namespace

std::array<char, kDoubleChars> g17(double value) {
  std::array<char, kDoubleChars> text{};
  char* out = text.data();
  const auto bits = std::bit_cast<std::uint64_t>(value);
  const int biased_exponent = static_cast<int>((bits >> 52) & 0x7FF);
  std::uint64_t mantissa = bits & ((std::uint64_t{1} << 52) - 1);
  if ((bits >> 63) != 0) {
    *out++ = '-';
  }
  if (biased_exponent == 0x7FF) {
    put(out, mantissa != 0 ? "nan" : "inf");
    return text;
  }
  if (biased_exponent == 0 && mantissa == 0) {
    put(out, "0");
    return text;
  }
  // |value| = mantissa * 2^binary_exponent exactly (IEEE 754 binary64).
  int binary_exponent = -1074;
  if (biased_exponent != 0) {
    mantissa |= std::uint64_t{1} << 52;
    binary_exponent = biased_exponent - 1075;
  }
  write_g(significant_digits(mantissa, binary_exponent), out);
  return text;
}

}  // namespace format
