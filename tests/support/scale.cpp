#include "support/scale.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace kinsweep::testing {

double test_scale() {
  static const double scale = [] {
    const char* text = std::getenv("KINSWEEP_TEST_SCALE");
    if (text == nullptr || *text == '\0') return 1.0;
    char* end = nullptr;
    const double s = std::strtod(text, &end);
    if (*end != '\0' || !(s > 0.0) || !std::isfinite(s)) {
      std::fprintf(stderr, "KINSWEEP_TEST_SCALE='%s' is not a positive number; using 1\n", text);
      return 1.0;
    }
    return s;
  }();
  return scale;
}

int scaled(int n, int at_least) {
  const double s = std::round(static_cast<double>(n) * test_scale());
  const int floor = std::min(n, at_least);
  return std::max(floor, static_cast<int>(std::min(s, 2.0e9)));
}

}  // namespace kinsweep::testing
