#include <decobench/cli/bounded_option.h>
#include <fmt/format.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>

namespace decobench::cli {
namespace {

std::string Number(double x) {
  if (std::fabs(x) >= 1e6 && std::floor(x) == x && std::fabs(x) < 9.3e18) {
    return fmt::format("{}", static_cast<long long>(x));
  }
  return fmt::format("{:g}", x);
}

}  // namespace

std::string DescribeBounds(const Bounds& b) {
  return fmt::format("{} from {} to {}{}", b.integer ? "an integer" : "a number", Number(b.min),
                     Number(b.max), b.unit.empty() ? "" : " " + b.unit);
}

std::string CheckBounded(const std::string& text, const Bounds& b) {
  const std::string must = "is not allowed: must be " + DescribeBounds(b);
  if (text.empty()) return must;
  if (b.integer) {
    // Parsed as signed 64 bits so that a negative value is seen as negative, never wrapped.
    long long v = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, v);
    if (ec == std::errc::result_out_of_range) return must;
    if (ec != std::errc() || ptr != end) return "is not an integer: must be " + DescribeBounds(b);
    if (static_cast<double>(v) < b.min || static_cast<double>(v) > b.max) return must;
    return "";
  }
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0') return "is not a number: must be " + DescribeBounds(b);
  if (!std::isfinite(v) || errno == ERANGE) return must;
  if (v < b.min || v > b.max) return must;
  return "";
}

}  // namespace decobench::cli
