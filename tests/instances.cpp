// SPDX-License-Identifier: BSD-2-Clause
// The definitions instances.hpp declares.
#include "instances.hpp"

namespace sailopt {
template class Sqp<CloseHauled, CondensedSubproblem<CloseHauled>>;
template class Sqp<Tack7, CondensedSubproblem<Tack7>>;
template class Sqp<Tack10, CondensedSubproblem<Tack10>>;
}  // namespace sailopt
