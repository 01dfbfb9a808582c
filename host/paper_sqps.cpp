// SPDX-License-Identifier: BSD-2-Clause
// The definitions paper_sqps.hpp declares.
#include "paper_sqps.hpp"

namespace sailopt {
template class Sqp<CloseHauled, CondensedSubproblem<CloseHauled>>;
template class Sqp<Tack7, CondensedSubproblem<Tack7>>;
template class Sqp<Tack10, CondensedSubproblem<Tack10>>;
template class Sqp<CloseHauledIn<float>, CondensedSubproblem<CloseHauledIn<float>>>;
template class Sqp<Tack7In<float>, CondensedSubproblem<Tack7In<float>>>;
template class Sqp<Tack10In<float>, CondensedSubproblem<Tack10In<float>>>;
}  // namespace sailopt
