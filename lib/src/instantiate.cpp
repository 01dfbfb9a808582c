// SPDX-License-Identifier: BSD-2-Clause
// Instantiates the library's templates for the paper's problems, so that
// every line of lib/ is compiled with warnings as errors.
#include "sailopt/models/sailboat/paper_problems.hpp"

namespace sailopt {
template class ShootingNlp<PaperProblem<1, Manoeuvre::kCloseHauled>>;
template class ShootingNlp<PaperProblem<7, Manoeuvre::kTack>>;
template class ShootingNlp<PaperProblem<10, Manoeuvre::kTack>>;
template class Sqp<CloseHauled, CondensedSubproblem<CloseHauled>>;
template class Sqp<Tack7, CondensedSubproblem<Tack7>>;
template class Sqp<Tack10, CondensedSubproblem<Tack10>>;
}  // namespace sailopt
