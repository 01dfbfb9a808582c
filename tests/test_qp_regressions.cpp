// SPDX-License-Identifier: BSD-2-Clause
// The fuzzing findings on the QP as
// regression tests, their data transcribed unchanged. Each problem is
// feasible (an exact rational LP said so, and the cold points
// are feasible), so: never kInfeasible; kOptimal only at a point that passes
// the independent KKT check below; every solve returns (the hangs).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "qp_kkt_check.hpp"
#include "sailopt/core/qp.hpp"

namespace {

using namespace sailopt;
constexpr double kInf = std::numeric_limits<double>::infinity();

template <int N, int ME, int MI, class R>
void check_honest(const QpProblem<N, ME, MI>& qp, const R& r) {
  INFO("status " << to_string(r.status) << ", iterations " << r.iterations);
  CHECK(r.status != QpStatus::kInfeasible);
  if (r.status == QpStatus::kOptimal) {
    CHECK(independent_kkt(qp, r));
  } else {  // documented: the last iterate with its residuals, which say it is no solution
    CHECK(!std::isnan(r.kkt.feasibility));
  }
}


TEST_CASE("qp regression: warm_start_wrong_optimal", "[qp]") {
  static QpProblem<8, 5, 1> qp;
  static QpSolver<8, 5, 1> solver;
  qp.H.setZero();
  qp.H(0, 0) = 8933.1030372933474;
  qp.H(1, 0) = 3719.9670285448428; qp.H(0, 1) = 3719.9670285448428;
  qp.H(1, 1) = 6467.9005486932147;
  qp.H(2, 0) = 0; qp.H(0, 2) = 0;
  qp.H(2, 1) = 0; qp.H(1, 2) = 0;
  qp.H(2, 2) = 1;
  qp.H(3, 0) = 0; qp.H(0, 3) = 0;
  qp.H(3, 1) = 0; qp.H(1, 3) = 0;
  qp.H(3, 2) = 0; qp.H(2, 3) = 0;
  qp.H(3, 3) = 1;
  qp.H(4, 0) = 0; qp.H(0, 4) = 0;
  qp.H(4, 1) = 0; qp.H(1, 4) = 0;
  qp.H(4, 2) = 0; qp.H(2, 4) = 0;
  qp.H(4, 3) = 0; qp.H(3, 4) = 0;
  qp.H(4, 4) = 1;
  qp.H(5, 0) = 0; qp.H(0, 5) = 0;
  qp.H(5, 1) = 0; qp.H(1, 5) = 0;
  qp.H(5, 2) = 0; qp.H(2, 5) = 0;
  qp.H(5, 3) = 0; qp.H(3, 5) = 0;
  qp.H(5, 4) = 0; qp.H(4, 5) = 0;
  qp.H(5, 5) = 1;
  qp.H(6, 0) = 0; qp.H(0, 6) = 0;
  qp.H(6, 1) = 0; qp.H(1, 6) = 0;
  qp.H(6, 2) = 0; qp.H(2, 6) = 0;
  qp.H(6, 3) = 0; qp.H(3, 6) = 0;
  qp.H(6, 4) = 0; qp.H(4, 6) = 0;
  qp.H(6, 5) = 0; qp.H(5, 6) = 0;
  qp.H(6, 6) = 1;
  qp.H(7, 0) = 0; qp.H(0, 7) = 0;
  qp.H(7, 1) = 0; qp.H(1, 7) = 0;
  qp.H(7, 2) = 0; qp.H(2, 7) = 0;
  qp.H(7, 3) = 0; qp.H(3, 7) = 0;
  qp.H(7, 4) = 0; qp.H(4, 7) = 0;
  qp.H(7, 5) = 0; qp.H(5, 7) = 0;
  qp.H(7, 6) = 0; qp.H(6, 7) = 0;
  qp.H(7, 7) = 1;
  qp.g << 660.60883497367831, -873.07545586327922, 0, 0.7969787136644535, -243.45769436179143, -0.098303196765087364, 1, 1.3075455863279162;
  qp.A.row(0) << 0, 0, 0, 0, 0, 0, 0, 0; qp.b[0] = 0;
  qp.A.row(1) << -0, -0, -0, 8.0154116121156641e-11, -0, -0, -0, -0; qp.b[1] = 0;
  qp.A.row(2) << 0, 0, 0, 0, 0, 0, 0, 0; qp.b[2] = 0;
  qp.A.row(3) << 4, -0.0001169909208819715, 0, 0.70333409628442811, -3, -3, 0.74596780346379798, -1; qp.b[3] = 1.7480837186236355;
  qp.A.row(4) << -9.0447852292668039e-11, 0, 0, -0.0080154116121156638, 0, 0, 0, 0; qp.b[4] = -1.8089570458533608e-10;
  qp.C.row(0) << 0, 7.2274357213702611, 0.8460669871061266, 0.00032063782711528189, 0, 0, 0, -0.0041686121919584955; qp.cl[0] = -kInf; qp.cu[0] = 2.9584700987463153;
  qp.xl[0] = 2; qp.xu[0] = 2;
  qp.xl[1] = 0.5; qp.xu[1] = 0.5;
  qp.xl[2] = -1.771999694819562; qp.xu[2] = -0.7719996948195621;
  qp.xl[3] = -kInf; qp.xu[3] = kInf;
  qp.xl[4] = 1; qp.xu[4] = 1;
  qp.xl[5] = 1.1659418631265739; qp.xu[5] = 6.7478446631570916;
  qp.xl[6] = 1; qp.xu[6] = 1.0061815823605706;
  qp.xl[7] = -kInf; qp.xu[7] = kInf;
  QpSettings set;
  set.max_iterations = 0;
  set.refinement_steps = 2;
  const auto cold = solver.solve(qp, set);  // copied: the result lives in the solver
  check_honest(qp, cold);
  QpWorkingSet<8, 1> ws;
  ws.rows[0] = 1;
  ws.bounds[0] = 1;
  ws.bounds[1] = 1;
  ws.bounds[2] = -1;
  ws.bounds[3] = 0;
  ws.bounds[4] = 1;
  ws.bounds[5] = 0;
  ws.bounds[6] = -1;
  ws.bounds[7] = -1;
  const auto warm = solver.solve(qp, set, &ws);
  check_honest(qp, warm);
  if (cold.status == QpStatus::kOptimal) {
    const auto ws_own = cold.working_set;
    const auto own = solver.solve(qp, set, &ws_own);
    check_honest(qp, own);
    CHECK(own.status == QpStatus::kOptimal);  // the optimal working set is a good start
  }
}

TEST_CASE("qp regression: optimal_but_fixed_bound_violated_extreme", "[qp]") {
  static QpProblem<8, 5, 1> qp;
  static QpSolver<8, 5, 1> solver;
  qp.H.setZero();
  qp.H(0, 0) = 0.00020708018616006718;
  qp.H(1, 0) = 0; qp.H(0, 1) = 0;
  qp.H(1, 1) = 0.00020708018616006718;
  qp.H(2, 0) = 0; qp.H(0, 2) = 0;
  qp.H(2, 1) = 0; qp.H(1, 2) = 0;
  qp.H(2, 2) = 0.00020708018616006718;
  qp.H(3, 0) = 0; qp.H(0, 3) = 0;
  qp.H(3, 1) = 0; qp.H(1, 3) = 0;
  qp.H(3, 2) = 0; qp.H(2, 3) = 0;
  qp.H(3, 3) = 0.00020708018616006718;
  qp.H(4, 0) = 0; qp.H(0, 4) = 0;
  qp.H(4, 1) = 0; qp.H(1, 4) = 0;
  qp.H(4, 2) = 0; qp.H(2, 4) = 0;
  qp.H(4, 3) = 0; qp.H(3, 4) = 0;
  qp.H(4, 4) = 0.00020708018616006718;
  qp.H(5, 0) = 0; qp.H(0, 5) = 0;
  qp.H(5, 1) = 0; qp.H(1, 5) = 0;
  qp.H(5, 2) = 0; qp.H(2, 5) = 0;
  qp.H(5, 3) = 0; qp.H(3, 5) = 0;
  qp.H(5, 4) = 0; qp.H(4, 5) = 0;
  qp.H(5, 5) = 0.00020708018616006718;
  qp.H(6, 0) = 0; qp.H(0, 6) = 0;
  qp.H(6, 1) = 0; qp.H(1, 6) = 0;
  qp.H(6, 2) = 0; qp.H(2, 6) = 0;
  qp.H(6, 3) = 0; qp.H(3, 6) = 0;
  qp.H(6, 4) = 0; qp.H(4, 6) = 0;
  qp.H(6, 5) = 0; qp.H(5, 6) = 0;
  qp.H(6, 6) = 0.00020708018616006718;
  qp.H(7, 0) = 0; qp.H(0, 7) = 0;
  qp.H(7, 1) = 0; qp.H(1, 7) = 0;
  qp.H(7, 2) = 0; qp.H(2, 7) = 0;
  qp.H(7, 3) = 0; qp.H(3, 7) = 0;
  qp.H(7, 4) = 0; qp.H(4, 7) = 0;
  qp.H(7, 5) = 0; qp.H(5, 7) = 0;
  qp.H(7, 6) = 0; qp.H(6, 7) = 0;
  qp.H(7, 7) = 0.00020708018616006718;
  qp.g << 9.9191271839475095e+99, 9.9191271839475095e+99, 0.52321660181582352, 0.52321660181582352, 4, 2.2951094834821094e+29, 2.2951094834821094e+29, -1;
  qp.A.row(0) << 0, 0, 0, 0, 0, 0, 0, 0; qp.b[0] = 0;
  qp.A.row(1) << 0, 0, 0, 0, 9.7549401083390571e-11, 0, 0, 0; qp.b[1] = -3.9019760433356228e-10;
  qp.A.row(2) << -0, -0, -0, 1.3493553063248643e-11, -0, -0, -0, -0; qp.b[2] = -2.4438083666391723e-12;
  qp.A.row(3) << -8838788433661402, -68.447394522011137, 4, -0.67953002212558178, 3694209.2011902127, -1, 0.091467154955367377, 0; qp.b[3] = -14776864.539019769;
  qp.A.row(4) << 0, 0, 0, 0, 0, 0, 0, 0; qp.b[4] = 0;
  qp.C.row(0) << -0, -0, -0, -0, -0, -0, -0, -0; qp.cl[0] = 0; qp.cu[0] = 0;
  qp.xl[0] = 0; qp.xu[0] = 0;
  qp.xl[1] = -1; qp.xu[1] = 80.843823910887309;
  qp.xl[2] = 0.44617074845502402; qp.xu[2] = 1.5;
  qp.xl[3] = -1.1811093308918899; qp.xu[3] = 9.4891279468986029e+29;
  qp.xl[4] = -kInf; qp.xu[4] = kInf;
  qp.xl[5] = 29.857328145265893; qp.xu[5] = 29.857328145265893;
  qp.xl[6] = 4.3202868696116585e-31; qp.xu[6] = 4.3202868696116585e-31;
  qp.xl[7] = -0.96374456397344932; qp.xu[7] = -0.96374456397344932;
  QpSettings set;
  set.max_iterations = 10;
  set.refinement_steps = 1;
  const auto cold = solver.solve(qp, set);  // copied: the result lives in the solver
  check_honest(qp, cold);
  if (cold.status == QpStatus::kOptimal) {
    const auto ws_own = cold.working_set;
    const auto own = solver.solve(qp, set, &ws_own);
    check_honest(qp, own);
    CHECK(own.status == QpStatus::kOptimal);  // the optimal working set is a good start
  }
}

TEST_CASE("qp regression: hang_warm_start_moderate_H2I", "[qp]") {
  static QpProblem<8, 3, 5> qp;
  static QpSolver<8, 3, 5> solver;
  qp.H.setZero();
  qp.H(0, 0) = 2;
  qp.H(1, 0) = 0; qp.H(0, 1) = 0;
  qp.H(1, 1) = 2;
  qp.H(2, 0) = 0; qp.H(0, 2) = 0;
  qp.H(2, 1) = 0; qp.H(1, 2) = 0;
  qp.H(2, 2) = 2;
  qp.H(3, 0) = 0; qp.H(0, 3) = 0;
  qp.H(3, 1) = 0; qp.H(1, 3) = 0;
  qp.H(3, 2) = 0; qp.H(2, 3) = 0;
  qp.H(3, 3) = 2;
  qp.H(4, 0) = 0; qp.H(0, 4) = 0;
  qp.H(4, 1) = 0; qp.H(1, 4) = 0;
  qp.H(4, 2) = 0; qp.H(2, 4) = 0;
  qp.H(4, 3) = 0; qp.H(3, 4) = 0;
  qp.H(4, 4) = 2;
  qp.H(5, 0) = 0; qp.H(0, 5) = 0;
  qp.H(5, 1) = 0; qp.H(1, 5) = 0;
  qp.H(5, 2) = 0; qp.H(2, 5) = 0;
  qp.H(5, 3) = 0; qp.H(3, 5) = 0;
  qp.H(5, 4) = 0; qp.H(4, 5) = 0;
  qp.H(5, 5) = 2;
  qp.H(6, 0) = 0; qp.H(0, 6) = 0;
  qp.H(6, 1) = 0; qp.H(1, 6) = 0;
  qp.H(6, 2) = 0; qp.H(2, 6) = 0;
  qp.H(6, 3) = 0; qp.H(3, 6) = 0;
  qp.H(6, 4) = 0; qp.H(4, 6) = 0;
  qp.H(6, 5) = 0; qp.H(5, 6) = 0;
  qp.H(6, 6) = 2;
  qp.H(7, 0) = 0; qp.H(0, 7) = 0;
  qp.H(7, 1) = 0; qp.H(1, 7) = 0;
  qp.H(7, 2) = 0; qp.H(2, 7) = 0;
  qp.H(7, 3) = 0; qp.H(3, 7) = 0;
  qp.H(7, 4) = 0; qp.H(4, 7) = 0;
  qp.H(7, 5) = 0; qp.H(5, 7) = 0;
  qp.H(7, 6) = 0; qp.H(6, 7) = 0;
  qp.H(7, 7) = 2;
  qp.g << 1, 0, 0, 0.045986114290074001, 0.84170290684367122, -7.7154192416266119, 0.02824597543297476, -3;
  qp.A.row(0) << 1, 92.44678416113527, 68.068970778973068, 68.068970778973068, -0.60238040741588472, -0.00028004882887006945, 0, -0.0098196383611810472; qp.b[0] = 36780.135780123419;
  qp.A.row(1) << 0, -0.022432288090333409, 2.7312123292896917, -1, -3.7216754406042551, -0.0015701533531700673, 0, 0; qp.b[1] = -541.17574999184058;
  qp.A.row(2) << 0, 0, 0, 0, 0, 0, 0, 0; qp.b[2] = 0;
  qp.C.row(0) << -0, -0, -0, -0, -0, -0, -0, -0; qp.cl[0] = -kInf; qp.cu[0] = kInf;
  qp.C.row(1) << 0, 0.87359426260776685, -1, 910.27695124742513, 79.742122529945831, -3, 0, 1; qp.cl[1] = -kInf; qp.cu[1] = 490311.03903681802;
  qp.C.row(2) << 0.0063543144884412907, 0, -220.23346303501944, -0.00033768215457389173, -1, -0.00076665903715571833, 0.043015182726787282, 0; qp.cl[2] = -123.97551631726502; qp.cu[2] = kInf;
  qp.C.row(3) << 0, 0, 0.00078359655146105142, 0.00056484321355001143, 0.00056484321355001143, -1, -2, -551.26268406195163; qp.cl[3] = -kInf; qp.cu[3] = kInf;
  qp.C.row(4) << -551.26268406195163, -69.622339208056758, 3, -0.0092027161058976133, -0.0092027161058976133, -0.0092027161058976133, -680.75074387731752, 3; qp.cl[4] = -82.560280950061141; qp.cu[4] = 577.22456684119538;
  qp.xl[0] = -64.321940108339049; qp.xu[0] = 0.0045216296635385671;
  qp.xl[1] = 1; qp.xu[1] = 1;
  qp.xl[2] = -kInf; qp.xu[2] = 0.41972991531242854;
  qp.xl[3] = 538.07335011825751; qp.xu[3] = 538.56732635996036;
  qp.xl[4] = 1; qp.xu[4] = 1;
  qp.xl[5] = 6.901197833218891; qp.xu[5] = 6.901197833218891;
  qp.xl[6] = 0.0095345998321507593; qp.xu[6] = 0.0095345998321507593;
  qp.xl[7] = -1; qp.xu[7] = 3;
  QpSettings set;
  set.max_iterations = 0;
  set.refinement_steps = 2;
  const auto cold = solver.solve(qp, set);  // copied: the result lives in the solver
  check_honest(qp, cold);
  QpWorkingSet<8, 5> ws;
  ws.rows[0] = 1;
  ws.rows[1] = 1;
  ws.rows[2] = -1;
  ws.rows[3] = 1;
  ws.rows[4] = -1;
  ws.bounds[0] = 0;
  ws.bounds[1] = 0;
  ws.bounds[2] = -1;
  ws.bounds[3] = 0;
  ws.bounds[4] = 1;
  ws.bounds[5] = 0;
  ws.bounds[6] = 0;
  ws.bounds[7] = 1;
  const auto warm = solver.solve(qp, set, &ws);
  check_honest(qp, warm);
  CHECK(warm.status == QpStatus::kOptimal);  // an ordinary strictly convex QP: the warm start must not lose it
  if (cold.status == QpStatus::kOptimal) {
    const auto ws_own = cold.working_set;
    const auto own = solver.solve(qp, set, &ws_own);
    check_honest(qp, own);
    CHECK(own.status == QpStatus::kOptimal);  // the optimal working set is a good start
  }
}

TEST_CASE("qp regression: hang_extreme_magnitudes", "[qp]") {
  static QpProblem<8, 3, 5> qp;
  static QpSolver<8, 3, 5> solver;
  qp.H.setZero();
  qp.H(0, 0) = 1;
  qp.H(1, 0) = 0; qp.H(0, 1) = 0;
  qp.H(1, 1) = 1;
  qp.H(2, 0) = 0; qp.H(0, 2) = 0;
  qp.H(2, 1) = 0; qp.H(1, 2) = 0;
  qp.H(2, 2) = 1;
  qp.H(3, 0) = 0; qp.H(0, 3) = 0;
  qp.H(3, 1) = 0; qp.H(1, 3) = 0;
  qp.H(3, 2) = 0; qp.H(2, 3) = 0;
  qp.H(3, 3) = 1;
  qp.H(4, 0) = 0; qp.H(0, 4) = 0;
  qp.H(4, 1) = 0; qp.H(1, 4) = 0;
  qp.H(4, 2) = 0; qp.H(2, 4) = 0;
  qp.H(4, 3) = 0; qp.H(3, 4) = 0;
  qp.H(4, 4) = 1;
  qp.H(5, 0) = 0; qp.H(0, 5) = 0;
  qp.H(5, 1) = 0; qp.H(1, 5) = 0;
  qp.H(5, 2) = 0; qp.H(2, 5) = 0;
  qp.H(5, 3) = 0; qp.H(3, 5) = 0;
  qp.H(5, 4) = 0; qp.H(4, 5) = 0;
  qp.H(5, 5) = 1;
  qp.H(6, 0) = 0; qp.H(0, 6) = 0;
  qp.H(6, 1) = 0; qp.H(1, 6) = 0;
  qp.H(6, 2) = 0; qp.H(2, 6) = 0;
  qp.H(6, 3) = 0; qp.H(3, 6) = 0;
  qp.H(6, 4) = 0; qp.H(4, 6) = 0;
  qp.H(6, 5) = 0; qp.H(5, 6) = 0;
  qp.H(6, 6) = 1;
  qp.H(7, 0) = 0; qp.H(0, 7) = 0;
  qp.H(7, 1) = 0; qp.H(1, 7) = 0;
  qp.H(7, 2) = 0; qp.H(2, 7) = 0;
  qp.H(7, 3) = 0; qp.H(3, 7) = 0;
  qp.H(7, 4) = 0; qp.H(4, 7) = 0;
  qp.H(7, 5) = 0; qp.H(5, 7) = 0;
  qp.H(7, 6) = 0; qp.H(6, 7) = 0;
  qp.H(7, 7) = 1;
  qp.g << 1, -5615167467765316, -6.5462729839017321e-13, -1, -9.0775921263447021e+98, -7.4648661020828565e+99, -1, -985885404745555.62;
  qp.A.row(0) << 4, 0, 0, 0, 0, 3, -1, 0.00036556038757915623; qp.b[0] = 2;
  qp.A.row(1) << -3, -15840390.630960554, -161.05897611963073, -1, 5167.1625848783087, 0.00050762188143739983, 59494926375.21936, -9286793316548410; qp.b[1] = 0.85207904173342497;
  qp.A.row(2) << 1, 2, -7.7917143511100937e-101, 0, 0, 0, 0, 59020370.794232078; qp.b[2] = -1;
  qp.C.row(0) << 0, 0, 0, 0, 0, 0, 0, 0; qp.cl[0] = 0; qp.cu[0] = 1;
  qp.C.row(1) << 0, 0, -493.76668955519955, -1, 0, 4, 9.8602273594262606e+99, 0; qp.cl[1] = 5.0203707942320898e-09; qp.cu[1] = 6.3864027008468755e-05;
  qp.C.row(2) << 0, -0.33797207598992907, -17.653162432288095, 0, 0.76406500343327988, 10572976.272220958, 0, -9.7085526817730988e+29; qp.cl[2] = -3; qp.cu[2] = -1.9977912565804532;
  qp.C.row(3) << 1, 1, -1, -1, 0, 0.00075547417410543939, 0, -8.2900740062561988e-101; qp.cl[3] = -kInf; qp.cu[3] = kInf;
  qp.C.row(4) << 0, 0.00041750209811551088, 1, 1, -1, -3631494621194782, 0, 2; qp.cl[4] = 3.432516975661859e+29; qp.cu[4] = 3.432516975661859e+29;
  qp.xl[0] = 0; qp.xu[0] = 0;
  qp.xl[1] = 4.4643320363164719e+99; qp.xu[1] = kInf;
  qp.xl[2] = 2267.643244068056; qp.xu[2] = 2271.643244068056;
  qp.xl[3] = -66817730.983443968; qp.xu[3] = -66817730.983443968;
  qp.xl[4] = 5.246814679179064e+299; qp.xu[4] = 5.246814679179064e+299;
  qp.xl[5] = -kInf; qp.xu[5] = kInf;
  qp.xl[6] = 0; qp.xu[6] = 0;
  qp.xl[7] = -1.1444266422522276; qp.xu[7] = -0.14442664225222757;
  QpSettings set;
  set.max_iterations = 0;
  set.refinement_steps = 2;
  const auto cold = solver.solve(qp, set);  // copied: the result lives in the solver
  check_honest(qp, cold);
  QpWorkingSet<8, 5> ws;
  ws.rows[0] = -1;
  ws.rows[1] = -1;
  ws.rows[2] = 1;
  ws.rows[3] = 1;
  ws.rows[4] = 0;
  ws.bounds[0] = 1;
  ws.bounds[1] = 1;
  ws.bounds[2] = 1;
  ws.bounds[3] = 1;
  ws.bounds[4] = -1;
  ws.bounds[5] = -1;
  ws.bounds[6] = -1;
  ws.bounds[7] = -1;
  const auto warm = solver.solve(qp, set, &ws);
  check_honest(qp, warm);
  if (cold.status == QpStatus::kOptimal) {
    const auto ws_own = cold.working_set;
    const auto own = solver.solve(qp, set, &ws_own);
    check_honest(qp, own);
    CHECK(own.status == QpStatus::kOptimal);  // the optimal working set is a good start
  }
}

TEST_CASE("qp regression: warm_from_own_working_set_infeasible", "[qp]") {
  static QpProblem<8, 5, 1> qp;
  static QpSolver<8, 5, 1> solver;
  qp.H.setZero();
  qp.H(0, 0) = 91.18333714808881;
  qp.H(1, 0) = 0; qp.H(0, 1) = 0;
  qp.H(1, 1) = 91.197296062203165;
  qp.H(2, 0) = 0; qp.H(0, 2) = 0;
  qp.H(2, 1) = 0; qp.H(1, 2) = 0;
  qp.H(2, 2) = 94.18333714808881;
  qp.H(3, 0) = 0; qp.H(0, 3) = 0;
  qp.H(3, 1) = 0.08347020541510862; qp.H(1, 3) = 0.08347020541510862;
  qp.H(3, 2) = -0.44921365682459746; qp.H(2, 3) = -0.44921365682459746;
  qp.H(3, 3) = 92.487680908203671;
  qp.H(4, 0) = 0; qp.H(0, 4) = 0;
  qp.H(4, 1) = -1.380058560905892; qp.H(1, 4) = -1.380058560905892;
  qp.H(4, 2) = 4; qp.H(2, 4) = 4;
  qp.H(4, 3) = -6.2669402866625017; qp.H(3, 4) = -6.2669402866625017;
  qp.H(4, 4) = 3536.0648850352841;
  qp.H(5, 0) = 0; qp.H(0, 5) = 0;
  qp.H(5, 1) = -0.080884067354628802; qp.H(1, 5) = -0.080884067354628802;
  qp.H(5, 2) = 2.0318287937743191; qp.H(2, 5) = 2.0318287937743191;
  qp.H(5, 3) = -0.44535684119836266; qp.H(3, 5) = -0.44535684119836266;
  qp.H(5, 4) = -32.837314435197115; qp.H(4, 5) = -32.837314435197115;
  qp.H(5, 5) = 93.794927427720481;
  qp.H(6, 0) = 0; qp.H(0, 6) = 0;
  qp.H(6, 1) = -0.083387378700336745; qp.H(1, 6) = -0.083387378700336745;
  qp.H(6, 2) = -639.14941924162656; qp.H(2, 6) = -639.14941924162656;
  qp.H(6, 3) = -352.02579765893285; qp.H(3, 6) = -352.02579765893285;
  qp.H(6, 4) = -2714.3808535155727; qp.H(4, 6) = -2714.3808535155727;
  qp.H(6, 5) = -635.87452796215757; qp.H(5, 6) = -635.87452796215757;
  qp.H(6, 6) = 407335.48496348783;
  qp.H(7, 0) = 0; qp.H(0, 7) = 0;
  qp.H(7, 1) = -0.065582675390608122; qp.H(1, 7) = -0.065582675390608122;
  qp.H(7, 2) = 0.032549019607843135; qp.H(2, 7) = 0.032549019607843135;
  qp.H(7, 3) = -0.37410968818909973; qp.H(3, 7) = -0.37410968818909973;
  qp.H(7, 4) = 5.1179889754003369; qp.H(4, 7) = 5.1179889754003369;
  qp.H(7, 5) = 0.43299832352024087; qp.H(5, 7) = 0.43299832352024087;
  qp.H(7, 6) = -27.551897452508797; qp.H(6, 7) = -27.551897452508797;
  qp.H(7, 7) = 144.68250183212425;
  qp.g << -0.8687418936446174, -0.8687418936446174, -0.44448004882887004, 6.7260242618448167, 0.35213244831006341, -0.0082720683604180969, -3, 3;
  qp.A.row(0) << 0.00077633325703822375, -2, 0, -2, 201.8616006713969, 982.72678721293971, -0.97738612954909587, -0.97738612954909587; qp.b[0] = -199.42826802602849;
  qp.A.row(1) << 7.7633325703822381e-12, -2e-08, -6.3027389944304566e-11, -2e-08, 2.018616006713969e-06, 9.8272678721293981e-06, -9.7738612954909582e-09, -9.7738612954909582e-09; qp.b[1] = -1.9942987402951471e-06;
  qp.A.row(2) << 1, 48.229190508888387, 0.0082656595712214849, 3, -1, 0, 8.0331120775158311, -774.41062027924011; qp.b[2] = 80.862931551830016;
  qp.A.row(3) << 7.3461509117265589, 0.00043196765087357905, 1, 6.0410467689021141, -1, -1, 0, -1; qp.b[3] = 2.6711023581452156;
  qp.A.row(4) << 1, -0.058385595483329514, 931.6700999465935, 770.99259937438001, 0.98672465094987416, 0.0084609750514991998, 0.074082551308461086, 1; qp.b[4] = 624.11599704530875;
  qp.C.row(0) << 0, 0, -1, 0.00038542763408865488, 0, 0.0030095368886854357, 0, 0.0045339131761654074; qp.cl[0] = -kInf; qp.cu[0] = kInf;
  qp.xl[0] = -0.046839230945296406; qp.xu[0] = kInf;
  qp.xl[1] = 0; qp.xu[1] = 1.0777431906614785;
  qp.xl[2] = -kInf; qp.xu[2] = 0.25481040665293353;
  qp.xl[3] = -kInf; qp.xu[3] = 661.26142519264522;
  qp.xl[4] = 0.79890135042343791; qp.xu[4] = 1.0046349279011215;
  qp.xl[5] = -kInf; qp.xu[5] = -0.40131227588311447;
  qp.xl[6] = -2.909742885481041; qp.xu[6] = kInf;
  qp.xl[7] = 0; qp.xu[7] = 0;
  QpSettings set;
  set.max_iterations = 0;
  set.refinement_steps = 2;
  const auto cold = solver.solve(qp, set);  // copied: the result lives in the solver
  check_honest(qp, cold);
  if (cold.status == QpStatus::kOptimal) {
    const auto ws_own = cold.working_set;
    const auto own = solver.solve(qp, set, &ws_own);
    check_honest(qp, own);
    CHECK(own.status == QpStatus::kOptimal);  // the optimal working set is a good start
  }
}

TEST_CASE("qp regression: singular_H_accepted_false_infeasible", "[qp]") {
  static QpProblem<8, 5, 1> qp;
  static QpSolver<8, 5, 1> solver;
  qp.H.setZero();
  qp.H(0, 0) = 1;
  qp.H(1, 0) = -1; qp.H(0, 1) = -1;
  qp.H(1, 1) = 5;
  qp.H(2, 0) = 0; qp.H(0, 2) = 0;
  qp.H(2, 1) = 0; qp.H(1, 2) = 0;
  qp.H(2, 2) = 0.00048422158635397141;
  qp.H(3, 0) = 0.48708323796444652; qp.H(0, 3) = 0.48708323796444652;
  qp.H(3, 1) = 197.9717555504694; qp.H(1, 3) = 197.9717555504694;
  qp.H(3, 2) = 2.1835468941542731; qp.H(2, 3) = 2.1835468941542731;
  qp.H(3, 3) = 783926.91631687095;
  qp.H(4, 0) = 874.20462348363469; qp.H(0, 4) = 874.20462348363469;
  qp.H(4, 1) = -874.20546990157925; qp.H(1, 4) = -874.20546990157925;
  qp.H(4, 2) = 0.0012632203245421781; qp.H(2, 4) = 0.0012632203245421781;
  qp.H(4, 3) = 245144.72972402914; qp.H(3, 4) = 245144.72972402914;
  qp.H(4, 4) = 842596.71612951101;
  qp.H(5, 0) = -2; qp.H(0, 5) = -2;
  qp.H(5, 1) = -2; qp.H(1, 5) = -2;
  qp.H(5, 2) = -12.15338764169058; qp.H(2, 5) = -12.15338764169058;
  qp.H(5, 3) = -537827.34453290363; qp.H(3, 5) = -537827.34453290363;
  qp.H(5, 4) = -156389.74474786248; qp.H(4, 5) = -156389.74474786248;
  qp.H(5, 5) = 610092.23734968493;
  qp.H(6, 0) = 62.917524986648353; qp.H(0, 6) = 62.917524986648353;
  qp.H(6, 1) = 62.917524986648353; qp.H(1, 6) = 62.917524986648353;
  qp.H(6, 2) = -0.022005035477225921; qp.H(2, 6) = -0.022005035477225921;
  qp.H(6, 3) = 6174.6861265472407; qp.H(3, 6) = 6174.6861265472407;
  qp.H(6, 4) = 55002.707763706654; qp.H(4, 6) = 55002.707763706654;
  qp.H(6, 5) = 1921.5952605020218; qp.H(5, 6) = 1921.5952605020218;
  qp.H(6, 6) = 995256.96224110527;
  qp.H(7, 0) = -1; qp.H(0, 7) = -1;
  qp.H(7, 1) = 1.0006601968413824; qp.H(1, 7) = 1.0006601968413824;
  qp.H(7, 2) = 0.010213949403856492; qp.H(2, 7) = 0.010213949403856492;
  qp.H(7, 3) = 53.263293250256623; qp.H(3, 7) = 53.263293250256623;
  qp.H(7, 4) = -860.8626509454599; qp.H(4, 7) = -860.8626509454599;
  qp.H(7, 5) = -2105.0179176476768; qp.H(5, 7) = -2105.0179176476768;
  qp.H(7, 6) = -1267317.6915603271; qp.H(6, 7) = -1267317.6915603271;
  qp.H(7, 7) = 1673613.7878888787;
  qp.g << -0.00022600137331197067, 0.00015854123750667527, 1, 1, 0.071935606927595958, 8.1689173723964288, 5.1924925612268247, 0;
  qp.A.row(0) << 13.206683451590751, 1, 1, 1, 0.61358052948805986, 4, 1, -0.00010124361028458073; qp.b[0] = -869.27340526915737;
  qp.A.row(1) << 1.649652857251851, 1, 1, 1, 0, -1, 0, 26.100556954299226; qp.b[1] = -3.4781730114249001;
  qp.A.row(2) << -7.6580453192950326, -7.6580453192950326, -0.019670405127031356, -0.019670405127031356, 0.22020294499122617, 0, -9.2974746318760975, -9.2974746318760975; qp.b[2] = 8072.9111127200367;
  qp.A.row(3) << 0.086642252231631967, 1.1555657282368204, 0, 786.83146410315112, -1, -1, -92.672617685206376, 1; qp.b[3] = 78105.149244705972;
  qp.A.row(4) << 1, -310.4753185320821, -0.3933623254749371, -0.0025734340428778513, -0.0088085755703059439, 214.77073319600203, 0.00074660868238345926, -1; qp.b[4] = 107.00411723430473;
  qp.C.row(0) << 1, -1, -0.045189593347066452, -7.6836804760814825, 0, 0.36775768673228049, -1, -0.0046828412298771651; qp.cl[0] = 890.51987769130244; qp.cu[0] = 892.51987769130244;
  qp.xl[0] = -kInf; qp.xu[0] = 521.17189288166617;
  qp.xl[1] = -0.00083849851224536507; qp.xu[1] = -0.00030872053101396214;
  qp.xl[2] = -0.0038467994201571657; qp.xu[2] = kInf;
  qp.xl[3] = -kInf; qp.xu[3] = -1;
  qp.xl[4] = 0.018834210727092394; qp.xu[4] = 2.0188342107270922;
  qp.xl[5] = 0.29398794537270168; qp.xu[5] = 1.5;
  qp.xl[6] = -kInf; qp.xu[6] = kInf;
  qp.xl[7] = -kInf; qp.xu[7] = 0.00089254596780346303;
  QpSettings set;
  set.max_iterations = 0;
  set.refinement_steps = 2;
  const auto cold = solver.solve(qp, set);  // copied: the result lives in the solver
  check_honest(qp, cold);
  QpWorkingSet<8, 1> ws;
  ws.rows[0] = 0;
  ws.bounds[0] = -1;
  ws.bounds[1] = 1;
  ws.bounds[2] = 0;
  ws.bounds[3] = 0;
  ws.bounds[4] = -1;
  ws.bounds[5] = 1;
  ws.bounds[6] = -1;
  ws.bounds[7] = 1;
  const auto warm = solver.solve(qp, set, &ws);
  check_honest(qp, warm);
  if (cold.status == QpStatus::kOptimal) {
    const auto ws_own = cold.working_set;
    const auto own = solver.solve(qp, set, &ws_own);
    check_honest(qp, own);
    CHECK(own.status == QpStatus::kOptimal);  // the optimal working set is a good start
  }
}

TEST_CASE("qp regression: cold_false_infeasible_tiny_rows", "[qp]") {
  static QpProblem<8, 5, 1> qp;
  static QpSolver<8, 5, 1> solver;
  qp.H.setZero();
  qp.H(0, 0) = 2;
  qp.H(1, 0) = 3; qp.H(0, 1) = 3;
  qp.H(1, 1) = 10;
  qp.H(2, 0) = 0; qp.H(0, 2) = 0;
  qp.H(2, 1) = 0; qp.H(1, 2) = 0;
  qp.H(2, 2) = 10.005925017606463;
  qp.H(3, 0) = 0.00099243152513923852; qp.H(0, 3) = 0.00099243152513923852;
  qp.H(3, 1) = 0.0029772945754177153; qp.H(1, 3) = 0.0029772945754177153;
  qp.H(3, 2) = 1.7625460126829404; qp.H(2, 3) = 1.7625460126829404;
  qp.H(3, 3) = 573.24213645160876;
  qp.H(4, 0) = 0; qp.H(0, 4) = 0;
  qp.H(4, 1) = 0; qp.H(1, 4) = 0;
  qp.H(4, 2) = -2.9989472508116419; qp.H(2, 4) = -2.9989472508116419;
  qp.H(4, 3) = 0.35343254689531256; qp.H(3, 4) = 0.35343254689531256;
  qp.H(4, 4) = 2.0001875788189993;
  qp.H(5, 0) = 0; qp.H(0, 5) = 0;
  qp.H(5, 1) = 0; qp.H(1, 5) = 0;
  qp.H(5, 2) = 0; qp.H(2, 5) = 0;
  qp.H(5, 3) = 0; qp.H(3, 5) = 0;
  qp.H(5, 4) = 0.037619749586609671; qp.H(4, 5) = 0.037619749586609671;
  qp.H(5, 5) = 16642.204709008845;
  qp.H(6, 0) = 0.0016661326009002832; qp.H(0, 6) = 0.0016661326009002832;
  qp.H(6, 1) = 0.0049983978027008493; qp.H(1, 6) = 0.0049983978027008493;
  qp.H(6, 2) = 27.39387061226066; qp.H(2, 6) = 27.39387061226066;
  qp.H(6, 3) = -15.617454690811078; qp.H(3, 6) = -15.617454690811078;
  qp.H(6, 4) = -9.1560938413373396; qp.H(4, 6) = -9.1560938413373396;
  qp.H(6, 5) = 112.60827011734307; qp.H(5, 6) = 112.60827011734307;
  qp.H(6, 6) = 87.412369345109582;
  qp.H(7, 0) = 0.00038121614404516667; qp.H(0, 7) = 0.00038121614404516667;
  qp.H(7, 1) = 0.0011436484321355001; qp.H(1, 7) = 0.0011436484321355001;
  qp.H(7, 2) = -2.3373545518606974e-07; qp.H(2, 7) = -2.3373545518606974e-07;
  qp.H(7, 3) = -7.2260597239187836e-05; qp.H(3, 7) = -7.2260597239187836e-05;
  qp.H(7, 4) = -0.00072650830328227479; qp.H(4, 7) = -0.00072650830328227479;
  qp.H(7, 5) = -42.75149373955464; qp.H(5, 7) = -42.75149373955464;
  qp.H(7, 6) = 6.6654344009163635; qp.H(6, 7) = 6.6654344009163635;
  qp.H(7, 7) = 55.905463599630515;
  qp.g << -1, 0, 0, 0, -0.009842221713588159, -0.009842221713588159, 51.714351110093837, 0;
  qp.A.row(0) << -697.59670405127031, -697.59670405127031, 202.50247959105815, 7.8295567254139016, 0.73502708476386625, -3.4962996871900511, -1, 0; qp.b[0] = -6216.140341446594;
  qp.A.row(1) << 0, 0, 0, 0, 0, 0, 0, 0; qp.b[1] = 0;
  qp.A.row(2) << -6.9759670405127036e-06, -6.976012419317922e-06, 2.0250247959105815e-06, 7.829556725413902e-08, 7.3502708476386623e-09, -3.496299687190051e-08, -1e-08, 0; qp.b[2] = -6.2161447134194067e-05;
  qp.A.row(3) << -6.9759670405196806e-06, -6.976012419324899e-06, 2.0250247959126068e-06, 7.8295567254217318e-08, 7.3502708476460135e-09, -3.4962996871935477e-08, -1.0000000000010001e-08, 0; qp.b[3] = -6.216144713425626e-05;
  qp.A.row(4) << 1, -0.066744487678339834, 0, 4, 3, 355.45891508354322, 0.011139085984588348, 0; qp.b[4] = 8.0989571587307729;
  qp.C.row(0) << -43.190661478599225, -0.97131303883421072, 0.057891203173876554, -3, -3, -3, -0.0059362172884718095, 2; qp.cl[0] = -344.47310462916431; qp.cu[0] = kInf;
  qp.xl[0] = 6.9632257572289618; qp.xu[0] = kInf;
  qp.xl[1] = 0.96343938353551528; qp.xu[1] = 4.9634393835355155;
  qp.xl[2] = -0.25848325322346838; qp.xu[2] = 1.057149614709697;
  qp.xl[3] = -kInf; qp.xu[3] = 4.1293472343022808;
  qp.xl[4] = 0; qp.xu[4] = 0;
  qp.xl[5] = -kInf; qp.xu[5] = kInf;
  qp.xl[6] = 0.5; qp.xu[6] = 0.5;
  qp.xl[7] = 0.20073243305104138; qp.xu[7] = 0.20073243305104138;
  QpSettings set;
  set.max_iterations = 0;
  set.refinement_steps = 2;
  const auto cold = solver.solve(qp, set);  // copied: the result lives in the solver
  check_honest(qp, cold);
  QpWorkingSet<8, 1> ws;
  ws.rows[0] = -1;
  ws.bounds[0] = 0;
  ws.bounds[1] = -1;
  ws.bounds[2] = -1;
  ws.bounds[3] = 0;
  ws.bounds[4] = 1;
  ws.bounds[5] = 0;
  ws.bounds[6] = 1;
  ws.bounds[7] = 1;
  const auto warm = solver.solve(qp, set, &ws);
  check_honest(qp, warm);
  if (cold.status == QpStatus::kOptimal) {
    const auto ws_own = cold.working_set;
    const auto own = solver.solve(qp, set, &ws_own);
    check_honest(qp, own);
    CHECK(own.status == QpStatus::kOptimal);  // the optimal working set is a good start
  }
}

// ---- The QP fuzz target's findings (tests/fuzz/fuzz_qp.cpp, <2,1,3>). In
// each the QP was right and the fuzzer's oracle was wrong; the tests keep
// the QP's answers, checked here from the mathematics of each problem.

// Found as "infeasible, but a vertex of the feasible set exists": the
// equality is x1 + x2 = 1 (-1812500 (x1 + x2) = -1812500) and the fixed row
// 2 is x1 + x2 = -1812500 / 15335424 = -0.1182, so no point is feasible.
// The oracle accepted a vertex at |x| ~ 1e6 because its tolerance, relative
// to |row||x| ~ 3e13, admitted a violation of O(1); it is exact now (GMP).
TEST_CASE("qp regression: fuzz, parallel equalities that contradict are infeasible", "[qp]") {
  static QpProblem<2, 1, 3> qp;
  static QpSolver<2, 1, 3> solver;
  qp.H << 6570312500000, 6570312500000, 6570312500000, 6570312500000;  // rank 1, PSD
  qp.g << -1812500, 0;
  qp.A << -1812500, -1812500;
  qp.b << -1812500;
  qp.C << 15335424, 15335424, 3.3125, 7.25, 15335424, 15335424;
  qp.cl << 15335424, -8, -1812500;
  qp.cu << 15335424, 15335424, -1812500;
  qp.xl << -1812500, 0;
  qp.xu << 1625000, 1250000;
  const auto& r = solver.solve(qp);
  CHECK(r.status == QpStatus::kInfeasible);
  CHECK(r.kkt.feasibility > 0.0);  // the last iterate, infeasible as the status says
}

// Found as the same claim: row 1 has cl = cu = -inf (its upper side -inf
// excludes every point); the exact oracle had read an infinite side as
// "no bound" on both sides.
TEST_CASE("qp regression: fuzz, a row whose upper side is -inf is infeasible", "[qp]") {
  static QpProblem<2, 1, 3> qp;
  static QpSolver<2, 1, 3> solver;
  qp.H << 1128906250004, -2125000.0053750002, -2125000.0053750002, 4.00000722265625;
  qp.g << -0.0044375000000000005, -0.0050625000000000002;
  qp.A << -7.9375000000000008e-10, 0;
  qp.b << 0;
  qp.C << 0, 3.5625000000000004e-10, 5.7499999999999998e-10, 7.6875, 0, 0;
  qp.cl << -kInf, -kInf, 0;
  qp.cu << 6.866455078125e-05, -kInf, 0;
  qp.xl << 0, 0;
  qp.xu << 0, 0;
  QpSettings set;
  set.max_iterations = 1;
  const auto& r = solver.solve(qp, set);
  CHECK(r.status == QpStatus::kInfeasible);
}

// Found as "optimal at a point failing the independent KKT check": g = 0 and
// H = diag(0, 2.9e-19), so every feasible point is optimal (objective ~0);
// at the returned point H x underflows below the normal range, where the
// oracle's purely relative test (residual <= 1e-7 * 0) could not pass.
TEST_CASE("qp regression: fuzz, curvature that underflows is still optimal", "[qp]") {
  static QpProblem<2, 1, 3> qp;
  static QpSolver<2, 1, 3> solver;
  qp.H << 0, 0, 0, 2.8890625000000004e-19;
  qp.g << 0, 0;
  qp.A << 0, 0;
  qp.b << 0;
  qp.C << 1.4374999999999999e-10, 0, -0.0080000000000000002, 2, -0.0062500000000000003, 0.0013749999999999999;
  qp.cl << -3, -0.0, 2;
  qp.cu << 12.125, 7, kInf;
  qp.xl << -5062500, 0;
  qp.xu << 6, 49.5;
  QpWorkingSet<2, 3> ws;
  ws.rows = {1, -1, -1};
  ws.bounds = {-1, 0};
  const auto& r = solver.solve(qp, {}, &ws);
  REQUIRE(r.status == QpStatus::kOptimal);
  CHECK(independent_kkt(qp, r));
  CHECK(std::fabs(r.objective) <= 1e-12);  // 1/2 x'Hx with |x2| <= 49.5: at most 3.5e-16
}

}  // namespace

// H = h I (positive definite, only scaled), g = -s 1, a (sum x) = a,
// -c/2 <= c (x0 - x1) <= c/2: for every h, s, a, c > 0 the optimum is
// x = 0.25 in every component (min |x|^2 on sum x = 1, the C row inactive),
// objective h/8 - s. With h tiny against s the point is fixed only by |H||x|,
// below the rounding of the other terms; a certificate scaled by |row||x|
// once certified x ~ 1e22..1e268 with sum x = 1 violated by 1.
template <class Solver>
void check_scaled_sum(Solver& solver, double h, double s, double a, double c, bool must_solve) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  static QpProblem<4, 1, 1> q;
  q.H.setIdentity();
  q.H *= h;
  q.g.setConstant(-s);
  q.A.setConstant(a);
  q.b.setConstant(a);
  q.C << c, -c, 0, 0;
  q.cl.setConstant(-0.5 * c);
  q.cu.setConstant(0.5 * c);
  q.xl.setConstant(-kInf);
  q.xu.setConstant(kInf);
  const auto& r = solver.solve(q);
  INFO("h " << h << " s " << s << " a " << a << " c " << c << ": " << to_string(r.status) << ", x = " << r.x.transpose());
  CHECK(r.iterations <= qp_auto_max_iterations(4, 1, 1));
  if (must_solve) CHECK(r.status == QpStatus::kOptimal);
  if (r.status != QpStatus::kOptimal) {  // honest: the problem is feasible and bounded
    CHECK((r.status == QpStatus::kNumericalFailure || r.status == QpStatus::kIterationLimit));
    return;
  }
  // The certified point is the optimum: the accurate refinement stops once
  // its step is below 1e-9 (1 + |x|), so 1e-8 leaves room for its rounding.
  for (int i = 0; i < 4; ++i) CHECK(std::fabs(r.x[i] - 0.25) <= 1e-8);
  CHECK(std::fabs(r.objective - (h / 8 - s)) <= 1e-9 * (h / 8 + s));
  CHECK(independent_kkt(q, r));
}

TEST_CASE("qp regression: tiny H, the equality sum x = 1 and the optimum x = 0.25 kept", "[qp]") {
  static QpSolver<4, 1, 1> solver;
  // The reproducer's cases. Down to h = 1e-20 x is pinned to 1e-9 by what
  // the residual can show in double (its rounding through |H^-1| = 1/h);
  // below that no point is certified.
  for (double h : {1e-300, 1e-100, 1e-60, 1e-40, 1e-30, 1e-20, 1.0})
    check_scaled_sum(solver, h, 1.0, 1.0, 1.0, h >= 1e-20);
  // The family: h from 1e-300 to 1, the data scaled likewise (seeded).
  std::mt19937 rng(2028);
  std::uniform_real_distribution<double> exponent(-300.0, 0.0), data(-150.0, 150.0);
  int solved = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double h = std::pow(10.0, exponent(rng)), s = std::pow(10.0, data(rng));
    const double a = std::pow(10.0, data(rng)), c = std::pow(10.0, data(rng));
    check_scaled_sum(solver, h, s, a, c, false);
    solved += solver.result().status == QpStatus::kOptimal;
  }
  INFO(solved << " of 300 solved");
  CHECK(solved >= 50);  // not a test that passes by refusing everything (measured: 62)
}

// QPCBOEI2's structure (Maros & Meszaros): a large multiplier against a
// bound. x0 + e x1 = 1 + e (e = 2^-27) and x0 <= 1 meet at x = (1, 1), where
// 1/2 |x|^2 is least (x1 >= 1 on the feasible set); the equality's multiplier
// is -1/e = -2^27 and the bound's +2^27 - 1, which cancel to the size of the
// data (|s| = |H||x| + |g| ~ 2). kN - 2 more variables (x_i = 1 at their
// bound, multiplier 1) and twelve inactive rows give the sums the size of
// the problem (kN = 143: QPCBOEI2's n). A rounding allowance of (n + rows +
// 1) eps times the largest term, 2^28 (n + 13) eps ~ 1e-5 at n = 143, is
// beyond the tolerance of 1e-9 |s| it tests.
template <int kN>
void check_large_multiplier_at_bound() {
  constexpr double e = 1.0 / (1 << 27);
  static QpProblem<kN, 1, 12> q;
  static QpSolver<kN, 1, 12> solver;
  q.clear();
  q.H.setIdentity();
  q.A(0, 0) = 1.0;
  q.A(0, 1) = e;
  q.b[0] = 1.0 + e;
  q.xu[0] = 1.0;
  for (int i = 2; i < kN; ++i) {
    q.g[i] = -2.0;
    q.xu[i] = 1.0;
  }
  std::mt19937 rng(32);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int k = 0; k < 12; ++k) {
    for (int j = 0; j < kN; ++j) q.C(k, j) = unit(rng);
    q.cu[k] = 10.0 * kN;  // |row'x| <= kN near the optimum
  }
  const auto& r = solver.solve(q);
  INFO("n = " << kN << ": " << to_string(r.status) << ", y_eq " << r.y_eq[0] << ", y_bound0 " << r.y_bound[0]);
  REQUIRE(r.status == QpStatus::kOptimal);
  CHECK(r.iterations <= qp_auto_max_iterations(kN, 1, 12));
  CHECK(r.attempts == 1);
  CHECK(independent_kkt(q, r));
  for (int i = 0; i < kN; ++i) CHECK(std::fabs(r.x[i] - 1.0) <= 1e-9);  // the optimum by construction
  CHECK(r.y_eq[0] == Approx(-1.0 / e).epsilon(1e-9));
  CHECK(r.y_bound[0] == Approx(1.0 / e - 1.0).epsilon(1e-9));
  const double largest = std::fabs(r.y_eq[0]) + std::fabs(r.y_bound[0]);
  CHECK((kN + 13 + 1) * std::numeric_limits<double>::epsilon() * largest > 1e-9 * 2.0);  // the structure's point
  // From its own working set the whole set is installed at once: no
  // working-set change is left to make, and the same point is certified.
  const QpWorkingSet<kN, 12> ws = r.working_set;
  const auto& w = solver.solve(q, {}, &ws);
  REQUIRE(w.status == QpStatus::kOptimal);
  CHECK(w.iterations == 0);
  CHECK(independent_kkt(q, w));
  for (int i = 0; i < kN; ++i) CHECK(std::fabs(w.x[i] - 1.0) <= 1e-9);
}

TEST_CASE("qp regression: a large multiplier against a bound is certified (QPCBOEI2's structure)", "[qp]") {
  check_large_multiplier_at_bound<20>();
  check_large_multiplier_at_bound<143>();
}

// min 1/2 |x|^2 - 10 sum x with x_k + x_{k+1}/2 <= 1 (cyclic): the
// unconstrained minimum x = 10 violates every row, so a cold solve adds
// them one at a time.
constexpr int kChainN = 12;
QpProblem<kChainN, 0, kChainN>& chain_qp() {
  static QpProblem<kChainN, 0, kChainN> q;
  q.clear();
  q.H.setIdentity();
  q.g.setConstant(-10.0);
  for (int k = 0; k < kChainN; ++k) {
    q.C(k, k) = 1.0;
    q.C(k, (k + 1) % kChainN) = 0.5;
    q.cu[k] = 1.0;
  }
  return q;
}

// A run ends at max_iterations loop passes; the retries (warm, then cold)
// are reported as attempts, never added to the count.
TEST_CASE("qp regression: reported iterations never exceed the cap, attempts apart", "[qp]") {
  constexpr int kN = kChainN, kI = kChainN;
  auto& q = chain_qp();
  static QpSolver<kN, 0, kI> solver;
  const auto& full = solver.solve(q);
  REQUIRE(full.status == QpStatus::kOptimal);
  const int needed = full.iterations;
  REQUIRE(needed >= 6);
  QpWorkingSet<kN, kI> wrong{};
  wrong.clear();
  for (int j = 0; j < kN; ++j) wrong.bounds[j] = 0;
  for (int k = 0; k < kI; k += 2) wrong.rows[k] = -1;  // lower sides: all inactive at the optimum
  for (int k = 0; k < kI; ++k) q.cl[k] = -50.0;
  for (int cap = 1; cap < needed; ++cap) {
    QpSettings s;
    s.max_iterations = cap;
    const auto& r = solver.solve(q, s, &wrong);
    INFO("cap " << cap << ": " << to_string(r.status) << ", iterations " << r.iterations << ", attempts " << r.attempts);
    CHECK(r.iterations <= cap);
    CHECK(r.status == QpStatus::kIterationLimit);
    CHECK(r.attempts == 2);  // warm, then cold: both at the cap
  }
}

// A non-optimal result keeps its last iterate and working set: a caller can
// inspect it (its residuals are those of that point) and warm-start from it.
TEST_CASE("qp regression: an iteration-limit result keeps its iterate for a warm start", "[qp]") {
  constexpr int kN = kChainN, kI = kChainN;
  const auto& q = chain_qp();
  static QpSolver<kN, 0, kI> solver;
  const auto& cold = solver.solve(q);
  REQUIRE(cold.status == QpStatus::kOptimal);
  const int cold_iterations = cold.iterations;
  const Eigen::Matrix<double, kN, 1> x_opt = cold.x;
  QpSettings capped;
  capped.max_iterations = cold_iterations / 2;
  const auto& part = solver.solve(q, capped);
  REQUIRE(part.status == QpStatus::kIterationLimit);
  REQUIRE(part.x.allFinite());
  double viol = 0.0;  // recomputed at the returned point
  for (int k = 0; k < kI; ++k) viol = std::max(viol, q.C.row(k).dot(part.x) - q.cu[k]);
  CHECK(part.kkt.feasibility == Approx(viol).margin(1e-12));
  CHECK(viol > 1e-6);  // an unfinished point: not feasible yet
  int in_set = 0;
  for (int k = 0; k < kI; ++k) in_set += part.working_set.rows[k] != 0;
  CHECK(in_set > 0);
  const QpWorkingSet<kN, kI> ws = part.working_set;
  const auto& warm = solver.solve(q, {}, &ws);
  REQUIRE(warm.status == QpStatus::kOptimal);
  CHECK(warm.iterations < cold_iterations);
  CHECK((warm.x - x_opt).lpNorm<Eigen::Infinity>() <= 1e-12);  // one optimum (H = I: unique)
}

// A problem in static storage starts zero-filled (every bound 0 fixes its
// variable); clear() is the reset state, no bounds and no rows, from which
// a caller sets only what the problem has. The same problem built on the
// stack with every field written gives the same solve, to the bit.
TEST_CASE("qp: a QP in static storage posed from the reset state solves as a stack one does", "[qp]") {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr int kN = 8, kE = 1, kI = 3;
  static QpProblem<kN, kE, kI> stat;  // zero-filled
  stat.clear();
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::Matrix<double, kN, kN> m;
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j) m(i, j) = unit(rng);
  stat.H = m * m.transpose() + Eigen::Matrix<double, kN, kN>::Identity();
  for (int j = 0; j < kN; ++j) stat.g[j] = 3.0 * unit(rng);
  stat.A.row(0).setConstant(1.0);
  stat.b[0] = 1.0;
  stat.C(0, 0) = 1.0;  // one row with one side; two rows left absent
  stat.C(0, 1) = -1.0;
  stat.cu[0] = 0.1;
  stat.xl[2] = 0.0;  // two bounds; six variables left free
  stat.xu[5] = 0.2;

  QpProblem<kN, kE, kI> stack;
  stack.H = stat.H;
  stack.g = stat.g;
  stack.A = stat.A;
  stack.b = stat.b;
  stack.C.setZero();
  stack.C(0, 0) = 1.0;
  stack.C(0, 1) = -1.0;
  stack.cl << -kInf, -kInf, -kInf;
  stack.cu << 0.1, kInf, kInf;
  stack.xl << -kInf, -kInf, 0.0, -kInf, -kInf, -kInf, -kInf, -kInf;
  stack.xu << kInf, kInf, kInf, kInf, kInf, 0.2, kInf, kInf;

  static QpSolver<kN, kE, kI> solver;
  const auto& a = solver.solve(stat);
  REQUIRE(a.status == QpStatus::kOptimal);
  const auto x = a.x;
  const int it = a.iterations;
  const auto& b = solver.solve(stack);
  REQUIRE(b.status == QpStatus::kOptimal);
  CHECK(b.iterations == it);
  CHECK((b.x - x).lpNorm<Eigen::Infinity>() == 0.0);
  CHECK(independent_kkt(stack, b));
  // Without clear() the zero-filled bounds pin every variable at 0, which
  // the equality sum x = 1 cannot meet: that is the trap clear() removes.
  static QpProblem<kN, kE, kI> raw;
  raw.H = stat.H;
  raw.g = stat.g;
  raw.A = stat.A;
  raw.b = stat.b;
  CHECK(solver.solve(raw).status == QpStatus::kInfeasible);
}
