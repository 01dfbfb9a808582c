// SPDX-License-Identifier: BSD-2-Clause
// Probe points inside the QP solver and the condensing: where a profiling
// build (the firmware's sailopt_profile_fw, firmware/phase_profile.hpp)
// counts the work of each step. The solver and the condensing take a Probe
// type parameter whose Scope is constructed at the start of a step and
// destroyed at its end; the default, NoProbe, compiles to nothing, so every
// other build carries none of it.
#pragma once

namespace sailopt {

enum class ProbePoint : unsigned char {
  kQpChecks,        // settings and input checks, constraint states (O(n^2 + nm))
  kQpCholesky,      // H = L L'
  kQpFormJ,         // J = L^-T and the unconstrained minimum x0 = -J J'g
  kQpEqualities,    // the equalities forced in (without their rotations)
  kQpWarmStart,     // the warm-start constraints forced in (without their rotations)
  kQpPush,          // one constraint appended: Givens rotations of J, a column of R
  kQpDrop,          // one constraint removed: R and J re-triangularised
  kQpKktSolve,      // one Newton step on the working set's KKT system (not the refinement's)
  kQpDualLoop,      // the Goldfarb-Idnani loop: most violated constraint, ratio tests, steps
  kQpRefine,        // the refinement: its residual measures, Newton steps and copies
  kQpCertify,       // the published result and its scaled KKT check
  kCondenseSensitivity,  // Z_i, e_i and W_i
  kCondenseCurvature,    // H += W_i' H_i W_i and the gradient terms
  kCondenseRows,         // state bounds, path rows, coupling rows, simple bounds
  kCount
};
inline constexpr int kProbePoints = static_cast<int>(ProbePoint::kCount);

struct NoProbe {
  struct Scope {
    explicit constexpr Scope(ProbePoint) noexcept {}
  };
};

}  // namespace sailopt
