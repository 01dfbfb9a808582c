// SPDX-License-Identifier: BSD-2-Clause
// sailopt from C++: the paper's close-hauled problem with the header-only
// library (the solver is large: static storage, not the stack).
#include <cstdio>

#include "sailopt/models/sailboat/paper_problems.hpp"

int main() {
  sailopt::CloseHauled nlp;
  sailopt::CloseHauled::Vector x0;
  if (!nlp.initial_guess(x0)) return 1;
  static sailopt::OcpSqp<sailopt::CloseHauled> sqp;
  const auto& r = sqp.solve(nlp, x0);
  std::printf("close-hauled: %s, %d iterations, vmg %.4f m/s\n", sailopt::to_string(r.status), r.iterations,
              sailopt::vmg(nlp, r.x));
  return r.solved() ? 0 : 1;
}
