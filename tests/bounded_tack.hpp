// SPDX-License-Identifier: BSD-2-Clause
// tack10 with v_x <= 4.6 m/s at every node (the OCP layer's probe): v_x
// joins the masked states, and the bound is active at the optimum.
#pragma once

#include <array>

#include "sailopt/models/sailboat/paper_problems.hpp"

namespace sailopt::test {

struct BoundedTack10 : PaperProblem<10, Manoeuvre::kTack> {
  static constexpr std::array<bool, 5> kBoundedStates = {true, false, false, true, false};
  static constexpr double kVxMax = 4.6;  // m/s, below the unbounded optimum's peak
  template <class Data>
  void defaults(Data& d) const {
    PaperProblem::defaults(d);
    for (auto& up : d.x_upper) up[kVx] = kVxMax;
  }
};

}  // namespace sailopt::test
