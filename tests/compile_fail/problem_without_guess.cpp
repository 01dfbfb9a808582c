// SPDX-License-Identifier: BSD-2-Clause
// Must not compile: a problem on OcpDefaults without initial_guess. The
// message names the missing member, before ShootingNlp's constructor would
// call it. Built only by the test ocp_concept_names_a_missing_guess.
#include <array>

#include "sailopt/ocp/shooting_nlp.hpp"

struct NoGuess : sailopt::OcpDefaults<1, 1, 5> {
  template <class T>
  Status dynamics(const sailopt::Stage<0>&, const std::array<T, 1>& x, const std::array<T, 1>& u,
                  std::array<T, 1>& xdot) const {
    xdot[0] = x[0] + u[0];
    return Status::kOk;
  }
  template <class T>
  T stage_cost(const sailopt::Stage<0>&, const std::array<T, 1>&, const std::array<T, 1>& u) const {
    return u[0] * u[0];
  }
  template <class T>
  T terminal_cost(const sailopt::Stage<0>&, const std::array<T, 1>& x) const {
    return x[0] * x[0];
  }
  template <class Data>
  void defaults(Data& d) const {
    d.dt = 0.1;
  }
};

sailopt::ShootingNlp<NoGuess> nlp;
