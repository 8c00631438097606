#include "design/nlp.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

namespace pcdgen {
namespace {

using Ipopt::Index;
using Ipopt::Number;

double finite_or_infinite(double v) {
  // Ipopt reads |bound| >= 1e19 as "no bound".
  if (std::isinf(v)) return v > 0 ? 1e19 : -1e19;
  return v;
}

class Adapter : public Ipopt::TNLP {
 public:
  Adapter(const NonlinearProgram& p, const std::vector<double>& start) : p_(p), start_(start) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = static_cast<Index>(p_.x_lower.size());
    m = static_cast<Index>(p_.g_lower.size());
    nnz_jac_g = p_.jacobian_pattern ? static_cast<Index>(p_.jacobian_pattern->size()) : n * m;
    nnz_h_lag = !p_.lagrangian_hessian ? 0  // limited-memory approximation
                : p_.hessian_pattern   ? static_cast<Index>(p_.hessian_pattern->size())
                                       : n * (n + 1) / 2;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index i = 0; i < n; ++i) xl[i] = finite_or_infinite(p_.x_lower[i]), xu[i] = finite_or_infinite(p_.x_upper[i]);
    for (Index i = 0; i < m; ++i) gl[i] = finite_or_infinite(p_.g_lower[i]), gu[i] = finite_or_infinite(p_.g_upper[i]);
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    for (Index i = 0; i < n; ++i) x[i] = start_[i];
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    return guarded([&] { return p_.objective(x, f); });
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* g) override {
    return guarded([&] { return p_.gradient(x, g); });
  }
  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    return m == 0 || guarded([&] { return p_.constraints(x, g); });
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* row, Index* col, Number* values) override {
    if (values == nullptr && p_.jacobian_pattern) {
      std::copy(p_.jacobian_pattern->rows.begin(), p_.jacobian_pattern->rows.end(), row);
      std::copy(p_.jacobian_pattern->cols.begin(), p_.jacobian_pattern->cols.end(), col);
      return true;
    }
    if (values == nullptr) {
      for (Index i = 0; i < m; ++i)
        for (Index j = 0; j < n; ++j) row[i * n + j] = i, col[i * n + j] = j;
      return true;
    }
    return m == 0 || guarded([&] { return p_.constraint_jacobian(x, values); });
  }
  bool eval_h(Index n, const Number* x, bool, Number sigma, Index, const Number* lambda, bool, Index, Index* row,
              Index* col, Number* values) override {
    if (!p_.lagrangian_hessian) return false;
    if (p_.hessian_pattern) {
      if (values != nullptr) return guarded([&] { return p_.lagrangian_hessian(x, sigma, lambda, values); });
      std::copy(p_.hessian_pattern->rows.begin(), p_.hessian_pattern->rows.end(), row);
      std::copy(p_.hessian_pattern->cols.begin(), p_.hessian_pattern->cols.end(), col);
      return true;
    }
    Index k = 0;
    if (values == nullptr) {
      for (Index i = 0; i < n; ++i)
        for (Index j = 0; j <= i; ++j) row[k] = i, col[k] = j, ++k;
      return true;
    }
    std::vector<double> dense(static_cast<std::size_t>(n) * n);
    if (!guarded([&] { return p_.lagrangian_hessian(x, sigma, lambda, dense.data()); })) return false;
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j <= i; ++j) values[k++] = dense[static_cast<std::size_t>(j) * n + i];
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number, Number, Number, Number,
                             Number, Index, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    iterations = iter;
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number f, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    solution.assign(x, x + n);
    objective = f;
  }

  std::vector<double> solution;
  double objective = 0;
  int iterations = 0;

 private:
  // An exception must not unwind through Ipopt's Fortran-backed solver: report "cannot evaluate".
  template <class F>
  static bool guarded(F&& f) {
    try {
      return f();
    } catch (const std::exception&) {
      return false;
    }
  }
  const NonlinearProgram& p_;
  const std::vector<double>& start_;
};

std::string describe(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "converged";
    case Ipopt::Solved_To_Acceptable_Level:
      return "converged to an acceptable level";
    case Ipopt::Infeasible_Problem_Detected:
      return "the constraints are infeasible";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "did not converge within the iteration limit";
    case Ipopt::Restoration_Failed:
      return "restoration phase failed (no feasible point nearby)";
    case Ipopt::Error_In_Step_Computation:
      return "error in step computation";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "search direction became too small";
    case Ipopt::Diverging_Iterates:
      return "iterates diverged";
    case Ipopt::Invalid_Number_Detected:
      return "the problem could not be evaluated at the starting point";
    default:
      return "Ipopt stopped with status " + std::to_string(static_cast<int>(s));
  }
}

// Entries inside the matrix, each once; a Hessian's in its lower triangle.
void check_pattern(const std::optional<SparsePattern>& p, std::size_t rows, std::size_t cols, bool lower) {
  if (!p) return;
  if (p->rows.size() != p->cols.size()) throw std::logic_error("solve_nlp: sparse pattern rows and cols differ");
  std::set<std::pair<int, int>> seen;
  for (std::size_t k = 0; k < p->size(); ++k) {
    const int i = p->rows[k], j = p->cols[k];
    if (i < 0 || j < 0 || static_cast<std::size_t>(i) >= rows || static_cast<std::size_t>(j) >= cols ||
        (lower && j > i) || !seen.emplace(i, j).second)
      throw std::logic_error("solve_nlp: sparse pattern entry out of range, above the diagonal or repeated");
  }
}

}  // namespace

NlpResult solve_nlp(const NonlinearProgram& program, const std::vector<double>& start, const NlpOptions& options) {
  if (start.size() != program.x_lower.size() || program.x_upper.size() != program.x_lower.size() ||
      program.g_upper.size() != program.g_lower.size())
    throw std::logic_error("solve_nlp: inconsistent problem dimensions");
  check_pattern(program.jacobian_pattern, program.g_lower.size(), program.x_lower.size(), false);
  check_pattern(program.hessian_pattern, program.x_lower.size(), program.x_lower.size(), true);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", options.verbose ? 5 : 0);
  app->Options()->SetStringValue("sb", "yes");  // no banner
  app->Options()->SetStringValue("hessian_approximation", program.lagrangian_hessian ? "exact" : "limited-memory");
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  app->Options()->SetNumericValue("tol", options.tolerance);
  // Ipopt's default accepts constraint violations of 1e-4, larger than the distances some
  // designs measure; hold the constraints as tightly as the optimality tolerance.
  app->Options()->SetNumericValue("constr_viol_tol", options.tolerance);
  app->Options()->SetNumericValue("acceptable_constr_viol_tol", 10 * options.tolerance);
  app->Options()->SetNumericValue("acceptable_tol", 10 * options.tolerance);
  // Ipopt relaxes every bound by 1e-8 absolute by default: too much for distances of 1e-2.
  app->Options()->SetNumericValue("bound_relax_factor", 1e-12);
  // A sparse program here has a few dense rows (a formation's level, distance and pin rows touch
  // every robot). MUMPS's automatic ordering lets them fill the factor nearly dense; QAMD detects
  // quasi-dense rows and orders them last (64 robots: 19 s → 6 s for pcdgen design).
  if (program.jacobian_pattern || program.hessian_pattern) app->Options()->SetIntegerValue("mumps_pivot_order", 6);
  NlpResult result;
  if (app->Initialize("") != Ipopt::Solve_Succeeded) {
    result.status = "Ipopt could not be initialised";
    return result;
  }
  Ipopt::SmartPtr<Adapter> adapter = new Adapter(program, start);
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(adapter);
  result.status = describe(status);
  result.converged = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  result.x = adapter->solution.empty() ? start : adapter->solution;
  result.objective = adapter->objective;
  result.iterations = adapter->iterations;
  return result;
}

}  // namespace pcdgen
