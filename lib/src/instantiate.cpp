// Instantiates the library's templates for the paper's problems, so that
// every line of lib/ is compiled with warnings as errors.
#include "sailopt/models/sailboat/paper_problems.hpp"

namespace sailopt {
template class ShootingNlp<PaperProblem<1, Manoeuvre::kCloseHauled>>;
template class ShootingNlp<PaperProblem<7, Manoeuvre::kTack>>;
template class ShootingNlp<PaperProblem<10, Manoeuvre::kTack>>;

// The three SQPs, member by member but for the solve (and with it every
// private member, all of them called from it only): the firmware image
// firmware/main.cpp (sailopt_fw, built by default, the same flags and
// warnings as errors) compiles that solve for the same three problems, so it
// is not compiled here a second time (~60 CPU-s of the firmware build; the
// image itself is unchanged). The C API (lib/capi, warnings as errors)
// compiles it for them too.
#define SAILOPT_INSTANTIATE_SQP_BUT_SOLVE(Nlp)                                                              \
  extern template const OcpSqp<Nlp>::Result& OcpSqp<Nlp>::solve(Nlp&, const OcpSqp<Nlp>::Vector&,           \
                                                                 const OcpSqp<Nlp>::ConVector&,             \
                                                                 const OcpSqp<Nlp>::Vector&);               \
  template OcpSqp<Nlp>::Sqp(const SqpSettings&);                                                            \
  template const SqpSettings& OcpSqp<Nlp>::settings() const;                                                \
  template void OcpSqp<Nlp>::set_settings(const SqpSettings&);                                              \
  template const OcpSqp<Nlp>::WorkingSet& OcpSqp<Nlp>::working_set() const;                                 \
  template void OcpSqp<Nlp>::warm_start_working_set(const OcpSqp<Nlp>::WorkingSet&);                        \
  template CondensedSubproblem<Nlp>& OcpSqp<Nlp>::subproblem();                                             \
  template CondensedSubproblem<Nlp>::Qp& OcpSqp<Nlp>::qp_solver();                                          \
  template CondensedSubproblem<Nlp>::QpData& OcpSqp<Nlp>::qp_data();                                        \
  template const OcpSqp<Nlp>::Result& OcpSqp<Nlp>::solve(Nlp&, const OcpSqp<Nlp>::Vector&);
SAILOPT_INSTANTIATE_SQP_BUT_SOLVE(CloseHauled)
SAILOPT_INSTANTIATE_SQP_BUT_SOLVE(Tack7)
SAILOPT_INSTANTIATE_SQP_BUT_SOLVE(Tack10)
#undef SAILOPT_INSTANTIATE_SQP_BUT_SOLVE
}  // namespace sailopt
