// What NLopt's SLSQP costs per evaluation as a function of its constraint rows, at the sizes of
// the controller's solves (35 variables: one arm; 70: both). The problem is synthetic and the
// same at every row count: a dense least-squares objective and linear rows that stay inactive,
// far from the path, so that every run takes the same iterations and the difference between two
// row counts is the cost of the rows alone. SLSQP's subproblem carries 2n bound rows beside the
// m constraint rows, zero rows for infinite bounds (docs/benchmarks.md): the slope per row measured
// here prices those 2n rows too.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <nlopt.h>

#include "bench_common.hpp"
#include "support/random.hpp"

namespace {

constexpr int kEvaluations = 8;  // per solve: the holding phase of §5.3 takes 5-7

struct SyntheticProblem {
  int n = 0, m = 0;
  std::vector<double> A, b, G, r;  // f = 0.5 |A x - b|^2; rows G x - 10 <= 0
};

double objective(unsigned n, const double* x, double* grad, void* data) {
  auto& p = *static_cast<SyntheticProblem*>(data);
  double f = 0.0;
  for (unsigned i = 0; i < n; ++i) {
    double v = -p.b[i];
    for (unsigned j = 0; j < n; ++j) v += p.A[i * n + j] * x[j];
    p.r[i] = v;
    f += 0.5 * v * v;
  }
  if (grad != nullptr) {
    for (unsigned j = 0; j < n; ++j) {
      double g = 0.0;
      for (unsigned i = 0; i < n; ++i) g += p.A[i * n + j] * p.r[i];
      grad[j] = g;
    }
  }
  return f;
}

void rows(unsigned m, double* c, unsigned n, const double* x, double* grad, void* data) {
  const auto& p = *static_cast<const SyntheticProblem*>(data);
  for (unsigned k = 0; k < m; ++k) {
    double v = -10.0;
    for (unsigned j = 0; j < n; ++j) v += p.G[k * n + j] * x[j];
    c[k] = v;
    if (grad != nullptr) {
      for (unsigned j = 0; j < n; ++j) grad[k * n + j] = p.G[k * n + j];
    }
  }
}

// One SLSQP solve of kEvaluations evaluations from x = 0, per iteration of the benchmark.
// Arguments: variables, constraint rows. Counters: evals (per solve), subproblem_rows (m + 2n).
void BM_SlsqpRows(benchmark::State& state) {
  SyntheticProblem p;
  p.n = static_cast<int>(state.range(0));
  p.m = static_cast<int>(state.range(1));
  const auto n = static_cast<std::size_t>(p.n), m = static_cast<std::size_t>(p.m);
  vpc::test::Random rng(29);
  const double scale = 1.0 / std::sqrt(static_cast<double>(p.n));
  p.A.resize(n * n);
  for (double& v : p.A) v = scale * rng.uniform(-1.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) p.A[i * n + i] += 1.0;
  p.b.resize(n);
  for (double& v : p.b) v = rng.uniform(-1.0, 1.0);
  p.G.resize(m * n);
  for (double& v : p.G) v = scale * rng.uniform(-1.0, 1.0);
  p.r.resize(n);
  const std::vector<double> tolerances(std::max<std::size_t>(m, 1), 1e-8);
  const std::vector<double> lower(n, -HUGE_VAL), upper(n, HUGE_VAL);

  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, static_cast<unsigned>(p.n));
  bool ok = opt != nullptr && nlopt_set_min_objective(opt, objective, &p) == NLOPT_SUCCESS &&
            nlopt_set_lower_bounds(opt, lower.data()) == NLOPT_SUCCESS &&
            nlopt_set_upper_bounds(opt, upper.data()) == NLOPT_SUCCESS &&
            nlopt_set_maxeval(opt, kEvaluations) == NLOPT_SUCCESS &&
            nlopt_set_ftol_rel(opt, 1e-15) == NLOPT_SUCCESS;
  if (ok && p.m > 0) {
    ok = nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(p.m), rows, &p,
                                          tolerances.data()) == NLOPT_SUCCESS;
  }
  if (!ok) {
    state.SkipWithError("SLSQP setup failed");
    if (opt != nullptr) nlopt_destroy(opt);
    return;
  }
  std::vector<double> x(n);
  long evaluations = 0, solves = 0;
  for (auto _ : state) {
    std::fill(x.begin(), x.end(), 0.0);
    double f = 0.0;
    const nlopt_result rc = nlopt_optimize(opt, x.data(), &f);
    if (rc < 0) {
      state.SkipWithError(("nlopt_optimize returned " + std::to_string(rc)).c_str());
      break;
    }
    evaluations += nlopt_get_numevals(opt);
    ++solves;
    benchmark::DoNotOptimize(f);
  }
  nlopt_destroy(opt);
  // The comparison between row counts holds only while no row comes near active.
  std::vector<double> c(m);
  if (p.m > 0)
    rows(static_cast<unsigned>(p.m), c.data(), static_cast<unsigned>(p.n), x.data(), nullptr, &p);
  if (!c.empty() && *std::max_element(c.begin(), c.end()) > -1.0) {
    state.SkipWithError("a row came near active: the rows would change the path");
  }
  const double per_solve =
      solves > 0 ? static_cast<double>(evaluations) / static_cast<double>(solves) : 0.0;
  state.counters["evals"] = per_solve;
  state.counters["subproblem_rows"] = static_cast<double>(p.m + 2 * p.n);
}
BENCHMARK(BM_SlsqpRows)
    ->ArgNames({"vars", "rows"})
    ->ArgsProduct({{35, 70}, {0, 60, 200}})
    ->Unit(benchmark::kMicrosecond)
    ->Apply(vpc::bench::spread);

}  // namespace
