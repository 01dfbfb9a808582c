// SPDX-License-Identifier: BSD-2-Clause
// The SQPs of the paper's three problems, compiled once for the test
// executables (instances.cpp, the library sailopt_test_instances): a test
// translation unit that includes this header before its first solve calls
// them instead of instantiating Sqp::solve for each size again (about 20
// CPU-s per size and translation unit at -O1).
#pragma once

#include "sailopt/models/sailboat/paper_problems.hpp"

namespace sailopt {
extern template class Sqp<CloseHauled, CondensedSubproblem<CloseHauled>>;
extern template class Sqp<Tack7, CondensedSubproblem<Tack7>>;
extern template class Sqp<Tack10, CondensedSubproblem<Tack10>>;
}  // namespace sailopt
