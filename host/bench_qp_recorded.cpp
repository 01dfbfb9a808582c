// SPDX-License-Identifier: BSD-2-Clause
// The QPs sailopt's SQP and controller actually solve (host/qp_recorder.hpp:
// `sailopt paper`, `sailopt mpc`, `sailopt mpc --rti`), solved again, each
// cold and warm (from the working set its caller gave), timed: per family
// the median thread-CPU time per solve and the median iterations, then a
// least-squares fit of time against iterations over every cold solve (the
// fixed cost and the cost per iteration). No pass/fail: the last columns
// count results that were not optimal and the largest relative objective
// difference of a warm solve from the cold one; the last three, the cold
// solves again with refinement_steps = 0 (what the refinement buys: the
// certificate's own Newton step is left either way).
//
// Peers, if the build links them (CMake cache paths SAILOPT_DAQP_DIR,
// SAILOPT_QPOASES_DIR, each an install prefix built outside this tree): DAQP
// at its default settings (cold, and warm from the same working set as its
// starting active set), qpOASES with setToMPC() (cold: a QProblem made and
// initialised per solve). Their objectives are compared with sailopt's.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <limits>
#include <string>
#include <vector>

#include "qp_recorder.hpp"

#ifndef SAILOPT_HAVE_DAQP
#define SAILOPT_HAVE_DAQP 0
#endif
#ifndef SAILOPT_HAVE_QPOASES
#define SAILOPT_HAVE_QPOASES 0
#endif

#if SAILOPT_HAVE_DAQP
extern "C" {
#include <daqp/api.h>
}
#endif
#if SAILOPT_HAVE_QPOASES
#include <qpOASES.hpp>
#endif

namespace {

using namespace sailopt;

double thread_cpu_us() {
  std::timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e6 + double(t.tv_nsec) * 1e-3;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// The median CPU time of `repeats` calls of solve(), in us: the QPs take a
// few us, below the clock's resolution alone, so each sample times a batch.
template <class Solve>
double time_us(Solve&& solve, int repeats) {
  constexpr int kBatch = 10;
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = thread_cpu_us();
    for (int b = 0; b < kBatch; ++b) solve();
    t.push_back((thread_cpu_us() - t0) / kBatch);
  }
  return median(t);
}

struct Sample {
  double us;
  int iterations;
  bool optimal;
  double objective;
};

// One solver's solves of a family, cold or warm.
struct Series {
  std::vector<Sample> s;
  double median_us() const {
    std::vector<double> v;
    for (const Sample& x : s) v.push_back(x.us);
    return median(v);
  }
  double median_iterations() const {
    std::vector<double> v;
    for (const Sample& x : s) v.push_back(x.iterations);
    return median(v);
  }
  int failures() const {
    return int(std::count_if(s.begin(), s.end(), [](const Sample& x) { return !x.optimal; }));
  }
};

// t = a + b * iterations, least squares over every sample.
struct Fit {
  std::vector<double> t, it;
  void add(const Series& series) {
    for (const Sample& x : series.s) {
      t.push_back(x.us);
      it.push_back(x.iterations);
    }
  }
  void print(const char* who) const {
    const double n = double(t.size());
    double st = 0, si = 0, sii = 0, sti = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      st += t[k];
      si += it[k];
      sii += it[k] * it[k];
      sti += t[k] * it[k];
    }
    const double b = (n * sti - si * st) / (n * sii - si * si), a = (st - b * si) / n;
    std::printf("fit %-8s cold: %.2f us + %.3f us per iteration (%zu solves)\n", who, a, b, t.size());
  }
};

double relative_gap(double a, double b) { return std::fabs(a - b) / std::max(1.0, std::fabs(b)); }

// The peers see the problem as lb <= x <= ub, lbA <= [A; C] x <= ubA, H full
// and row-major (symmetric: the same), A row-major.
template <class Problem>
struct DenseForm {
  static constexpr int kN = decltype(Problem::H)::RowsAtCompileTime;
  static constexpr int kEq = decltype(Problem::A)::RowsAtCompileTime;
  static constexpr int kIneq = decltype(Problem::C)::RowsAtCompileTime;
  std::vector<double> H, g, A, lb, ub, lbA, ubA;
  DenseForm(const Problem& p, double inf) {
    auto clip = [inf](double v) { return std::max(-inf, std::min(inf, v)); };
    for (int i = 0; i < kN; ++i)
      for (int j = 0; j < kN; ++j) H.push_back(i >= j ? p.H(i, j) : p.H(j, i));
    for (int i = 0; i < kN; ++i) {
      g.push_back(p.g[i]);
      lb.push_back(clip(p.xl[i]));
      ub.push_back(clip(p.xu[i]));
    }
    for (int k = 0; k < kEq + kIneq; ++k) {
      for (int j = 0; j < kN; ++j) A.push_back(k < kEq ? p.A(k, j) : p.C(k - kEq, j));
      lbA.push_back(clip(k < kEq ? p.b[k] : p.cl[k - kEq]));
      ubA.push_back(clip(k < kEq ? p.b[k] : p.cu[k - kEq]));
    }
  }
  double objective(const std::vector<double>& x) const {
    double f = 0;
    for (int i = 0; i < kN; ++i) {
      f += g[i] * x[i];
      for (int j = 0; j < kN; ++j) f += 0.5 * x[i] * H[i * kN + j] * x[j];
    }
    return f;
  }
};

#if SAILOPT_HAVE_DAQP
// DAQP at its defaults; warm: its starting active set from the working set
// (equalities are active and immutable either way).
template <class Record>
Sample daqp_solve(const Record& rec, bool warm, int repeats) {
  using Form = DenseForm<decltype(rec.problem)>;
  Form f(rec.problem, DAQP_INF);
  const int n = Form::kN, m = n + Form::kEq + Form::kIneq;
  std::vector<double> bl(f.lb), bu(f.ub), x(n), lam(m);
  bl.insert(bl.end(), f.lbA.begin(), f.lbA.end());
  bu.insert(bu.end(), f.ubA.begin(), f.ubA.end());
  std::vector<int> sense0(m, 0);
  for (int k = 0; k < Form::kEq; ++k) sense0[n + k] = DAQP_ACTIVE | DAQP_IMMUTABLE;
  if (warm) {
    auto set = [&](int c, signed char side) {
      if (side != 0) sense0[c] = DAQP_ACTIVE | (side < 0 ? DAQP_LOWER : 0);
    };
    for (int j = 0; j < n; ++j) set(j, rec.warm_start.bounds[j]);
    for (int k = 0; k < Form::kIneq; ++k) set(n + Form::kEq + k, rec.warm_start.rows[k]);
  }
  std::vector<int> sense(sense0);
  DAQPProblem qp{};
  qp.n = n;
  qp.m = m;
  qp.ms = n;
  qp.H = f.H.data();
  qp.f = f.g.data();
  qp.A = f.A.data();
  qp.bupper = bu.data();
  qp.blower = bl.data();
  qp.sense = sense.data();
  DAQPResult res{};
  res.x = x.data();
  res.lam = lam.data();
  auto solve = [&] {
    sense = sense0;  // DAQP leaves its final active set there
    daqp_quadprog(&res, &qp, nullptr);
  };
  const double us = time_us(solve, repeats);
  return {us, res.iter, res.exitflag == DAQP_EXIT_OPTIMAL, f.objective(x)};
}
#endif

#if SAILOPT_HAVE_QPOASES
template <class Record>
Sample qpoases_solve(const Record& rec, int repeats) {
  using Form = DenseForm<decltype(rec.problem)>;
  Form f(rec.problem, qpOASES::INFTY);
  const int n = Form::kN, m = Form::kEq + Form::kIneq;
  std::vector<double> x(n);
  qpOASES::returnValue rv = qpOASES::SUCCESSFUL_RETURN;
  qpOASES::int_t nwsr = 0;
  auto solve = [&] {
    qpOASES::QProblem qp(n, m);
    qpOASES::Options o;
    o.setToMPC();
    o.printLevel = qpOASES::PL_NONE;
    qp.setOptions(o);
    nwsr = 10 * (n + m);
    rv = qp.init(f.H.data(), f.g.data(), f.A.data(), f.lb.data(), f.ub.data(), f.lbA.data(), f.ubA.data(), nwsr);
    qp.getPrimalSolution(x.data());
  };
  const double us = time_us(solve, repeats);
  return {us, int(nwsr), rv == qpOASES::SUCCESSFUL_RETURN, f.objective(x)};
}
#endif

struct Fits {
  Fit sailopt, daqp, qpoases;
};

// One family: each QP cold and warm, by sailopt and by the peers the build has.
template <class Record>
void bench_family(const char* family, const std::vector<Record>& records, int repeats, Fits& fits) {
  using Solver = typename Record::Solver;
  using Form = DenseForm<typename Solver::Problem>;
  static Solver solver;  // large: not on the stack
  Series cold, warm, plain, daqp_cold, daqp_warm, qpoases_cold;
  double warm_gap = 0, plain_gap = 0, daqp_gap = 0, qpoases_gap = 0;
  auto sailopt_sample = [&](const Record& rec, const typename Solver::WorkingSet* ws, int refinement_steps) {
    QpSettings settings = rec.settings;
    settings.refinement_steps = refinement_steps;
    const double us = time_us([&] { (void)solver.solve(rec.problem, settings, ws); }, repeats);
    const auto& r = solver.result();
    return Sample{us, r.iterations, r.status == QpStatus::kOptimal, r.objective};
  };
  for (const Record& rec : records) {
    cold.s.push_back(sailopt_sample(rec, nullptr, rec.settings.refinement_steps));
    const double f_cold = cold.s.back().objective;
    plain.s.push_back(sailopt_sample(rec, nullptr, 0));
    plain_gap = std::max(plain_gap, relative_gap(plain.s.back().objective, f_cold));
    if (rec.has_warm_start) {
      warm.s.push_back(sailopt_sample(rec, &rec.warm_start, rec.settings.refinement_steps));
      warm_gap = std::max(warm_gap, relative_gap(warm.s.back().objective, f_cold));
    }
#if SAILOPT_HAVE_DAQP
    daqp_cold.s.push_back(daqp_solve(rec, false, repeats));
    daqp_gap = std::max(daqp_gap, relative_gap(daqp_cold.s.back().objective, f_cold));
    if (rec.has_warm_start) daqp_warm.s.push_back(daqp_solve(rec, true, repeats));
#endif
#if SAILOPT_HAVE_QPOASES
    qpoases_cold.s.push_back(qpoases_solve(rec, repeats));
    qpoases_gap = std::max(qpoases_gap, relative_gap(qpoases_cold.s.back().objective, f_cold));
#endif
  }
  fits.sailopt.add(cold);
  fits.daqp.add(daqp_cold);
  fits.qpoases.add(qpoases_cold);
  std::printf("| %-12s (%2d, %d, %2d) | %5zu | %6.1f | %4.0f | %6.1f | %4.0f | %6.1f | %4.0f | %6.1f | %6.1f "
              "| %d/%d/%d/%d | %7.1e | %7.1e | %7.1e | %6.1f | %d | %7.1e |\n",
              family, Form::kN, Form::kEq, Form::kIneq, records.size(), cold.median_us(), cold.median_iterations(),
              warm.median_us(), warm.median_iterations(), daqp_cold.median_us(), daqp_cold.median_iterations(),
              daqp_warm.median_us(), qpoases_cold.median_us(), cold.failures(), warm.failures(),
              daqp_cold.failures(), qpoases_cold.failures(), warm_gap, daqp_gap, qpoases_gap, plain.median_us(),
              plain.failures(), plain_gap);
}

}  // namespace

// bench_qp_recorded [REPEATS [FAMILY]]: FAMILY (close-hauled, tack7, tack10,
// mpc, mpc --rti) alone, e.g. under a profiler.
int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const std::string only = argc > 2 ? argv[2] : "";
  auto wanted = [&](const char* family) { return only.empty() || only == family; };
  std::printf("Recorded QPs (sailopt paper, sailopt mpc, sailopt mpc --rti), each solved cold and warm;\n"
              "median thread-CPU us per solve (each the median of %d batches of 10), median iterations.\n"
              "DAQP %s, qpOASES %s.\n",
              repeats, SAILOPT_HAVE_DAQP ? "linked (defaults)" : "not linked",
              SAILOPT_HAVE_QPOASES ? "linked (setToMPC)" : "not linked");
  std::printf("| QPs (n, me, mi)            | count | cold us | it | warm us | it | DAQP cold | it | DAQP warm | qpOASES cold "
              "| non-optimal c/w/DAQP/qpOASES | warm gap | DAQP gap | qpOASES gap | no-refinement cold us | non-optimal | gap |\n");
  std::printf("|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n");
  Fits fits;
  for_each_scenario([&]<class Ocp>(const Scenario& s) {
    if (wanted(s.name)) bench_family(s.name, record_paper_qps<Ocp>(s), repeats, fits);
  });
  if (wanted("mpc")) bench_family("mpc", record_controller_qps<ControllerMode::kSqp>(), repeats, fits);
  if (wanted("mpc --rti")) bench_family("mpc --rti", record_controller_qps<ControllerMode::kRti>(), repeats, fits);
  fits.sailopt.print("sailopt");
  if (SAILOPT_HAVE_DAQP) fits.daqp.print("DAQP");
  if (SAILOPT_HAVE_QPOASES) fits.qpoases.print("qpOASES");
  std::printf("gap: largest |f - f_cold| / max(1, |f_cold|) against sailopt's cold solve (warm: sailopt's own)\n");
  return 0;
}
