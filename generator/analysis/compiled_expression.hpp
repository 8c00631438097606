#pragma once
// A GiNaC expression flattened into a small instruction list over a fixed list of variables, for
// the thousands of evaluations an Ipopt design makes (GiNaC's subs + evalf costs microseconds per
// call; this costs nanoseconds). Shared subexpressions are evaluated once. Only what the spec
// language produces is supported: numbers, π, +, ×, powers, sin cos tan exp log sqrt.
#include <ginac/ginac.h>

#include <Eigen/SparseCore>

#include <utility>
#include <vector>

namespace pcdgen {

class CanonicalOrder;

class CompiledExpression {
 public:
  CompiledExpression() = default;
  // Throws std::invalid_argument if `e` has a symbol outside `variables` or an unsupported node.
  CompiledExpression(const GiNaC::ex& e, const std::vector<GiNaC::symbol>& variables);
  double operator()(const double* values) const;
  bool is_zero() const { return code_.size() == 1 && code_[0].op == Op::constant && code_[0].value == 0; }

 private:
  enum class Op { constant, variable, add, mul, power_integer, power, sin, cos, tan, exp, log, sqrt };
  struct Instruction {
    Op op;
    double value = 0;          // constant
    int index = 0;             // variable index, or integer exponent
    int first = 0, count = 0;  // operand slots in operands_
  };
  int compile(const GiNaC::ex& e, const std::vector<GiNaC::symbol>& variables, GiNaC::exmap& seen,
              CanonicalOrder& order);
  std::vector<Instruction> code_;
  std::vector<int> operands_;
  mutable std::vector<double> slots_;
};

// A matrix of compiled entries, stored by its nonzero entries only (exact zero test at
// construction): a formation's Ds or ∂Ds/∂rⱼ has a handful of nonzeros per robot, so both the
// memory and the cost of an evaluation grow with those, not with rows × cols.
class CompiledMatrix {
 public:
  struct Entry {
    unsigned row = 0, col = 0;
    GiNaC::ex value;
  };
  CompiledMatrix() = default;
  CompiledMatrix(const GiNaC::matrix& m, const std::vector<GiNaC::symbol>& variables);
  CompiledMatrix(unsigned rows, unsigned cols, const std::vector<Entry>& nonzeros,
                 const std::vector<GiNaC::symbol>& variables);
  // The whole matrix, column-major (zeros included).
  void evaluate(const double* values, double* out_column_major) const;
  // The nonzero entries only, as (row, col, value), in a fixed order.
  void evaluate_nonzeros(const double* values, std::vector<Eigen::Triplet<double>>& out) const;
  // The (row, col) of each stored entry, in the order evaluate_nonzeros gives them: the symbolic
  // sparsity, the same at every point.
  std::vector<std::pair<unsigned, unsigned>> structure() const;
  unsigned rows() const { return rows_; }
  unsigned cols() const { return cols_; }
  std::size_t nonzeros() const { return entries_.size(); }

 private:
  struct Compiled {
    unsigned row, col;
    CompiledExpression value;
  };
  unsigned rows_ = 0, cols_ = 0;
  std::vector<Compiled> entries_;  // column-major order
};

}  // namespace pcdgen
