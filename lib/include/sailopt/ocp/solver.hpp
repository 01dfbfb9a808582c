// SPDX-License-Identifier: BSD-2-Clause
// The OCP solver: the SQP (core/sqp.hpp) on the condensed QP of a shooting
// NLP (ocp/condensing.hpp), for any OcpProblem P:
//   sailopt::OcpSqp<sailopt::ShootingNlp<P>> sqp;
#pragma once

#include "sailopt/core/sqp.hpp"
#include "sailopt/ocp/condensing.hpp"
#include "sailopt/ocp/shooting_nlp.hpp"

namespace sailopt {

template <class Nlp>
using OcpSqp = Sqp<Nlp, CondensedSubproblem<Nlp>>;

}  // namespace sailopt
