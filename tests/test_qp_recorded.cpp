// SPDX-License-Identifier: BSD-2-Clause
// The QPs sailopt's SQP and controller solve (host/qp_recorder.hpp), solved
// again cold and warm: each one the caller saw solved must come out optimal
// both ways, pass the independent KKT check (qp_kkt_check.hpp), and a warm
// solve must reach the cold solve's objective. A strictly convex QP (the
// callers convexify H) has one optimum, so the two objectives differ only by
// the rounding of two certified points: 1e-9 relative, the certificate's
// tolerance. No run may report more iterations than its cap.
#include <catch2/catch.hpp>

#include <cmath>

#include "qp_kkt_check.hpp"
#include "qp_recorder.hpp"

namespace {

using namespace sailopt;

template <class Record>
void check_cold_and_warm(const std::vector<Record>& records) {
  using Solver = typename Record::Solver;
  static Solver solver;
  int solved = 0, warm = 0;
  for (std::size_t k = 0; k < records.size(); ++k) {
    const Record& rec = records[k];
    if (rec.status != QpStatus::kOptimal) continue;  // the caller's own failure: not a timing case
    const auto& pb = rec.problem;
    const int cap = rec.settings.max_iterations > 0 ? rec.settings.max_iterations
                                                     : qp_auto_max_iterations(decltype(pb.H)::RowsAtCompileTime,
                                                                              decltype(pb.A)::RowsAtCompileTime,
                                                                              decltype(pb.C)::RowsAtCompileTime);
    const auto& cold = solver.solve(pb, rec.settings);
    INFO("QP " << k << " cold: " << to_string(cold.status) << ", " << cold.iterations << " iterations");
    REQUIRE(cold.status == QpStatus::kOptimal);
    CHECK(cold.iterations <= cap);
    CHECK(independent_kkt(pb, cold));
    const double f_cold = cold.objective;
    ++solved;
    if (!rec.has_warm_start) continue;
    const auto& w = solver.solve(pb, rec.settings, &rec.warm_start);
    INFO("warm: " << to_string(w.status) << ", " << w.iterations << " iterations, f " << w.objective << " cold "
                  << f_cold);
    REQUIRE(w.status == QpStatus::kOptimal);
    CHECK(w.iterations <= cap);
    CHECK(independent_kkt(pb, w));
    CHECK(std::fabs(w.objective - f_cold) <= 1e-9 * (1.0 + std::fabs(f_cold)));
    ++warm;
  }
  INFO(solved << " solved, " << warm << " warm");
  CHECK(solved >= 5);  // the runs did record their QPs (not a test that passes on none)
  CHECK(warm >= 4);
}

}  // namespace

TEST_CASE("qp recorded: the paper problems' QPs solved cold and warm", "[qp][recorded]") {
  for_each_scenario([]<class Ocp>(const Scenario& s) {
    INFO(s.name);
    check_cold_and_warm(record_paper_qps<Ocp>(s));
  });
}

TEST_CASE("qp recorded: the controller's QPs (SQP mode) solved cold and warm", "[qp][recorded]") {
  check_cold_and_warm(record_controller_qps<ControllerMode::kSqp>());  // the whole 120 s closed loop
}

TEST_CASE("qp recorded: the controller's QPs (RTI mode) solved cold and warm", "[qp][recorded]") {
  check_cold_and_warm(record_controller_qps<ControllerMode::kRti>());
}
