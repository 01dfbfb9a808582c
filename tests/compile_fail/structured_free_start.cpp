// SPDX-License-Identifier: BSD-2-Clause
// Must not compile: the structured QP subproblem on the paper's tack7,
// whose x_0 is free and tied to x_N by coupling rows; the message says to
// use the condensed path. Built only by the test structured_refuses_a_free_start.
#include "sailopt/models/sailboat/paper_problems.hpp"
#include "sailopt/ocp/structured_subproblem.hpp"

using Nlp = sailopt::ShootingNlp<sailopt::PaperProblem<7, sailopt::Manoeuvre::kTack>>;
sailopt::StructuredSubproblem<Nlp> subproblem;
