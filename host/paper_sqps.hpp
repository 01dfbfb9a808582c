// SPDX-License-Identifier: BSD-2-Clause
// The SQPs of the paper's three problems, in double and in float, compiled
// once per set of flags: for the CLI (paper_sqps.cpp, the library
// sailopt_paper_sqps, the build type's flags) and for the test executables
// (the same file, the library sailopt_test_instances, with assertions on).
// A translation unit that includes this header before its first solve calls
// them instead of instantiating Sqp::solve for each size again (about 20
// CPU-s per size and translation unit at -O1, more at -O3).
#pragma once

#include "sailopt/models/sailboat/paper_problems.hpp"

namespace sailopt {
extern template class Sqp<CloseHauled, CondensedSubproblem<CloseHauled>>;
extern template class Sqp<Tack7, CondensedSubproblem<Tack7>>;
extern template class Sqp<Tack10, CondensedSubproblem<Tack10>>;
extern template class Sqp<CloseHauledIn<float>, CondensedSubproblem<CloseHauledIn<float>>>;
extern template class Sqp<Tack7In<float>, CondensedSubproblem<Tack7In<float>>>;
extern template class Sqp<Tack10In<float>, CondensedSubproblem<Tack10In<float>>>;
}  // namespace sailopt
