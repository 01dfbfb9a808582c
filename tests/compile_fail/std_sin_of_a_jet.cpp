// SPDX-License-Identifier: BSD-2-Clause
// std::sin(jet) is rejected at compile time (the standard forbids overloads
// in std): the error names sin and the jet type; users write
// `using std::sin; sin(x)` or `sailopt::sin(x)` (core/jet.hpp).
#include "sailopt/core/jet.hpp"

sailopt::Jet<1, false> f(const sailopt::Jet<1, false>& x) { return std::sin(x); }
