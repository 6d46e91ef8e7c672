// One knob for the sample counts of the Monte-Carlo tests: the sanitizer builds
// (scripts/hardening) run a fraction of them, the normal build runs them all.
#pragma once

namespace kinsweep::testing {

/// The factor KINSWEEP_TEST_SCALE gives (default 1; must be a positive number).
double test_scale();

/// round(n · test_scale()), but never below min(n, at_least): the floor keeps the
/// hit-rate and boundary assertions of a test meaningful at small scales.
int scaled(int n, int at_least = 1);

}  // namespace kinsweep::testing
