// SPDX-License-Identifier: BSD-2-Clause
// Steady sailing: the boat's polar diagram on the OCP layer.
//
// A steady state is the paper's close-hauled formulation (section IV):
// N = 1, x_0 free, the coupling rows (29)-(31) make the RK4 step map
// (gamma, v) onto itself, and with one interval (31) forces omega = 0. Three
// goals on it:
//   kUpwindVmg    the paper's close-hauled problem (32)-(33): max v_x with
//                 the true wind along -x (w = (-W, 0)), course free
//   kDownwindVmg  the same, max -v_x: the best velocity made good downwind
//   kCourseSpeed  the course fixed, max boat speed |v|: one point of the polar
//
// The course constraint (kCourseSpeed), argued: the model is equivariant
// under rotations of the plane (forces (9)-(19) are built from the vectors s
// and v and the angles gamma, alpha measured from them), so instead of
// turning the velocity towards a course we turn the wind. The problem is
// solved in the course frame: the course is +x, the true wind comes from
// the true wind angle theta off the bow, w = W (-cos theta, +-sin theta)
// (course_wind below). Then
//   course constraint   v_{y,0} = 0: one more coupling row, linear with a
//                       constant coefficient, so an exact equality of every
//                       QP (a path constraint v x d = 0 would be a nonlinear
//                       two-sided row whose coefficients depend on d)
//   positive direction  v_{x,0} >= min_boat_speed: a bound at node 0
//   speed               |v| = v_{x,N}: the objective is the paper's (32), -v_{x,N}
// The course and W are runtime values: the wind is the problem's parameter
// vector (the model's wind_x, wind_y), set by set_wind().
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "sailopt/models/sailboat/paper_problems.hpp"

namespace sailopt {

enum class SteadyGoal : unsigned char { kCourseSpeed, kUpwindVmg, kDownwindVmg };

// Which side of the boat the true wind comes from in the course frame:
// kStarboard is the side of the paper's close-hauled optimum (37), v_y > 0
// with the wind along -x; kPort is its mirror image about the course.
enum class WindSide : unsigned char { kStarboard, kPort };

// The true wind of speed W (m/s) from theta (rad) off the bow of a boat on
// course +x: the paper's frame (w = (-W, 0)) rotated by -theta (starboard).
inline Wind course_wind(double speed, double theta, WindSide side) {
  const double sign = side == WindSide::kStarboard ? 1.0 : -1.0;
  return {-speed * std::cos(theta), sign * speed * std::sin(theta)};
}

// The true wind along -x, as in (26): the frame of the VMG problems.
inline Wind paper_frame_wind(double speed) { return {-speed, 0.0}; }

namespace detail {
// (29)-(31), and on a fixed course the row v_{y,0} = 0.
template <SteadyGoal kGoal>
constexpr auto steady_coupling() {
  constexpr auto periodic = paper_coupling<Manoeuvre::kCloseHauled>();
  if constexpr (kGoal != SteadyGoal::kCourseSpeed) {
    return periodic;
  } else {
    std::array<CouplingTerm, periodic.size() + 1> rows{};
    for (std::size_t k = 0; k < periodic.size(); ++k) rows[k] = periodic[k];
    rows[periodic.size()] = {5, false, kVy, 1.0};  // the course constraint
    return rows;
  }
}
}  // namespace detail

template <SteadyGoal kGoal>
struct SteadyStateProblem : PaperProblem<1, Manoeuvre::kCloseHauled> {
  using Base = PaperProblem<1, Manoeuvre::kCloseHauled>;
  static constexpr SteadyGoal kSteadyGoal = kGoal;
  static constexpr auto kCoupling = detail::steady_coupling<kGoal>();
  static constexpr int kNc = kGoal == SteadyGoal::kCourseSpeed ? 6 : 5;

  // The paper's dt (36) and parameters; the wind of p is the default parameter.
  explicit SteadyStateProblem(const ModelParams& p = kPaperParams) : Base(0.1, p) {}

  // -v_{x,N} (32): the speed on the course, or the VMG upwind; +v_{x,N} for downwind.
  template <class T>
  T terminal_cost(const Stage<kNp>&, const State<T>& x) const {
    if constexpr (kGoal == SteadyGoal::kDownwindVmg) return x[kVx];
    return -x[kVx];
  }

  // (33); on a fixed course also v_{x,0} >= min_boat_speed (the direction).
  template <class Data>
  void defaults(Data& d) const {
    Base::defaults(d);
    if constexpr (kGoal == SteadyGoal::kCourseSpeed) d.x_lower[0][kVx] = params.min_boat_speed;
  }

  // Appendix A (53)-(57) scaled by W / 5 m/s for the VMG problems (the
  // downwind one mirrored to v_x < 0); on a course, half the wind speed
  // along it with the sail at 5 deg to the side of the wind.
  template <class StateVec, class Controls>
  void initial_guess(StateVec& x0, Controls& u) const {
    Base::initial_guess(x0, u);
    const double scale = std::hypot(params.wind_x, params.wind_y) / 5.0;
    x0[kVx] *= scale;
    x0[kVy] *= scale;
    if constexpr (kGoal == SteadyGoal::kDownwindVmg) x0[kVx] = -x0[kVx];
    if constexpr (kGoal == SteadyGoal::kCourseSpeed) {
      x0[kGamma] = 0.0;
      x0[kVx] = 2.5 * scale;
      x0[kVy] = 0.0;
      // The sail on the side of the wind: a wind mirrored about the course
      // (wind_y -> -wind_y) gets the mirrored guess, hence the mirrored optimum.
      for (auto& ui : u) ui[kAlpha] = std::copysign(ui[kAlpha], params.wind_y);
    }
  }
};

template <SteadyGoal kGoal>
using SteadyNlp = ShootingNlp<SteadyStateProblem<kGoal>>;
using CourseSpeedNlp = SteadyNlp<SteadyGoal::kCourseSpeed>;
using UpwindVmgNlp = SteadyNlp<SteadyGoal::kUpwindVmg>;
using DownwindVmgNlp = SteadyNlp<SteadyGoal::kDownwindVmg>;

// The runtime wind of a steady-state NLP (its parameter vector).
template <class Nlp>
void set_wind(Nlp& nlp, const Wind& w) {
  nlp.data().parameters = {w.x, w.y};
}

// The true wind angle of a velocity v in the true wind w: the angle between
// v and the direction the wind comes from, -w, in [0, pi].
inline double true_wind_angle(double vx, double vy, const Wind& w) {
  return std::atan2(std::abs(vx * w.y - vy * w.x), -(vx * w.x + vy * w.y));
}

// Where no steady state exists: the course theorem. In a steady state the
// sail force (lift (9) normal to s, drag (16) along s) balances the keel
// force (lift (10) normal to v, drag (17) against v). The sail force leans
// back from the normal of s by the drag angle eps_a = atan(C_D/|C_L|) of the
// sail, the keel force from the normal of v by that of the keel, eps_h;
// opposite forces need beta = eps_a + eps_h, beta the apparent wind angle
// (between v and -s). Sailing forwards (v along the course, |v| > 0) turns
// -s = v - w towards v, so beta < twa. Hence a steady state needs
//   twa > 2 eps_min,  eps_min = min atan(C_D(phi) / |C_L(phi)|) over |phi| <= phi_l,
// with C_L of (14) and C_D of (20): a limit set by the lift model and the
// bounds on alpha and gamma (33). By (20), C_D/C_L = 0.01/C_L + C_L/(10 pi)
// is least at C_L = sqrt(0.1 pi) when the lift model reaches it within the
// bounds, else at the largest C_L there.

// The largest C_L of (14) over 0 <= phi <= phi_l: (14) is concave for
// phi > 0 (C_L'' = k^2 (e- - e+) < 0), so a golden-section search finds it.
inline double max_lift_coefficient(const ModelParams& p, double* at = nullptr) {
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double lo = 0.0, hi = p.angle_limit;
  for (int k = 0; k < 200 && hi - lo > 1e-15; ++k) {
    const double a = hi - ratio * (hi - lo), b = lo + ratio * (hi - lo);
    if (lift_coefficient(a, p) < lift_coefficient(b, p)) {
      lo = a;
    } else {
      hi = b;
    }
  }
  if (at != nullptr) *at = 0.5 * (lo + hi);
  return lift_coefficient(0.5 * (lo + hi), p);
}

// eps_min (rad): the least drag angle of sail or keel within the bounds.
inline double min_drag_angle(const ModelParams& p) {
  const double best_cl = std::sqrt(0.1 * std::numbers::pi);  // argmin of C_D/C_L by (20)
  const double cl = std::min(max_lift_coefficient(p), best_cl);
  return std::atan(drag_coefficient(cl) / cl);
}

// The true wind angle (rad) at and below which no steady state exists.
inline double min_steady_true_wind_angle(const ModelParams& p) { return 2.0 * min_drag_angle(p); }

}  // namespace sailopt
