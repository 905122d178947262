#include "wtim/io/parse_number.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <system_error>

namespace wtim {

std::optional<double> parse_finite_number(const std::string& text) {
  // The syntax from std::from_chars (decimal only: std::stod also read
  // "0x40" as 64), one optional leading '+' as people write it.
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') {
    ++begin;
    if (begin != end && *begin == '-') return std::nullopt;  // "+-1"; from_chars refuses a second '+'
  }
  if (begin == end) return std::nullopt;
  double v = 0.0;
  const std::from_chars_result r = std::from_chars(begin, end, v, std::chars_format::general);
  if (r.ptr != end || (r.ec != std::errc() && r.ec != std::errc::result_out_of_range)) return std::nullopt;
  // The value from strtod, whose range errors distinguish an overflow
  // (infinite: refused) from an underflow (1e-320, a subnormal or zero:
  // a finite number, which once was called "not a finite number").
  errno = 0;
  v = std::strtod(begin, nullptr);
  if (!std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace wtim
