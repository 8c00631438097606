#include "analysis/compiled_expression.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "symbolic/canonical_order.hpp"

namespace pcdgen {

using GiNaC::ex;

CompiledExpression::CompiledExpression(const ex& e, const std::vector<GiNaC::symbol>& variables) {
  GiNaC::exmap seen;  // subexpression -> instruction index (GiNaC shares equal subtrees)
  CanonicalOrder order;
  compile(e, variables, seen, order);
  slots_.resize(code_.size());
}

int CompiledExpression::compile(const ex& e, const std::vector<GiNaC::symbol>& variables, GiNaC::exmap& seen,
                                CanonicalOrder& order) {
  if (const auto it = seen.find(e); it != seen.end())
    return static_cast<int>(GiNaC::ex_to<GiNaC::numeric>(it->second).to_int());
  Instruction in{Op::constant};
  std::vector<int> args;
  if (GiNaC::is_a<GiNaC::numeric>(e)) {
    const auto v = GiNaC::ex_to<GiNaC::numeric>(e);
    if (!v.is_real()) throw std::invalid_argument("complex number in a compiled expression");
    in.value = v.to_double();
  } else if (e.is_equal(GiNaC::Pi)) {
    in.value = std::numbers::pi;
  } else if (GiNaC::is_a<GiNaC::symbol>(e)) {
    in.op = Op::variable;
    in.index = -1;
    for (std::size_t i = 0; i < variables.size(); ++i)
      if (e.is_equal(variables[i])) in.index = static_cast<int>(i);
    if (in.index < 0) throw std::invalid_argument("symbol outside the variable list in a compiled expression");
  } else if (GiNaC::is_a<GiNaC::add>(e) || GiNaC::is_a<GiNaC::mul>(e)) {
    in.op = GiNaC::is_a<GiNaC::add>(e) ? Op::add : Op::mul;
    // Canonical operand order: floating-point sums and products round the same in every run.
    for (const ex& op : order.operands(e)) args.push_back(compile(op, variables, seen, order));
  } else if (GiNaC::is_a<GiNaC::power>(e)) {
    const ex p = e.op(1);
    args.push_back(compile(e.op(0), variables, seen, order));
    if (GiNaC::is_a<GiNaC::numeric>(p) && GiNaC::ex_to<GiNaC::numeric>(p).is_integer() &&
        GiNaC::abs(GiNaC::ex_to<GiNaC::numeric>(p)) <= 64) {
      in.op = Op::power_integer;
      in.index = GiNaC::ex_to<GiNaC::numeric>(p).to_int();
    } else if (p.is_equal(GiNaC::numeric(1, 2))) {
      in.op = Op::sqrt;
    } else {
      in.op = Op::power;
      args.push_back(compile(p, variables, seen, order));
    }
  } else if (GiNaC::is_a<GiNaC::function>(e)) {
    const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
    if (name == "sin")
      in.op = Op::sin;
    else if (name == "cos")
      in.op = Op::cos;
    else if (name == "tan")
      in.op = Op::tan;
    else if (name == "exp")
      in.op = Op::exp;
    else if (name == "log")
      in.op = Op::log;
    else
      throw std::invalid_argument("unsupported function '" + name + "' in a compiled expression");
    args.push_back(compile(e.op(0), variables, seen, order));
  } else {
    throw std::invalid_argument("unsupported expression node in a compiled expression");
  }
  in.first = static_cast<int>(operands_.size());
  in.count = static_cast<int>(args.size());
  operands_.insert(operands_.end(), args.begin(), args.end());
  code_.push_back(in);
  const int index = static_cast<int>(code_.size()) - 1;
  seen[e] = index;
  return index;
}

double CompiledExpression::operator()(const double* values) const {
  if (code_.empty()) return 0;
  for (std::size_t k = 0; k < code_.size(); ++k) {
    const Instruction& in = code_[k];
    const int* a = operands_.data() + in.first;
    double v = 0;
    switch (in.op) {
      case Op::constant:
        v = in.value;
        break;
      case Op::variable:
        v = values[in.index];
        break;
      case Op::add:
        for (int i = 0; i < in.count; ++i) v += slots_[a[i]];
        break;
      case Op::mul:
        v = 1;
        for (int i = 0; i < in.count; ++i) v *= slots_[a[i]];
        break;
      case Op::power_integer: {
        const double b = slots_[a[0]];
        double p = 1;
        for (int i = 0; i < std::abs(in.index); ++i) p *= b;
        v = in.index < 0 ? 1 / p : p;
        break;
      }
      case Op::power:
        v = std::pow(slots_[a[0]], slots_[a[1]]);
        break;
      case Op::sin:
        v = std::sin(slots_[a[0]]);
        break;
      case Op::cos:
        v = std::cos(slots_[a[0]]);
        break;
      case Op::tan:
        v = std::tan(slots_[a[0]]);
        break;
      case Op::exp:
        v = std::exp(slots_[a[0]]);
        break;
      case Op::log:
        v = std::log(slots_[a[0]]);
        break;
      case Op::sqrt:
        v = std::sqrt(slots_[a[0]]);
        break;
    }
    slots_[k] = v;
  }
  return slots_.back();
}

CompiledMatrix::CompiledMatrix(const GiNaC::matrix& m, const std::vector<GiNaC::symbol>& variables)
    : rows_(m.rows()), cols_(m.cols()) {
  for (unsigned j = 0; j < cols_; ++j)
    for (unsigned i = 0; i < rows_; ++i)
      if (!m(i, j).is_zero()) entries_.push_back({i, j, CompiledExpression(m(i, j), variables)});
}

CompiledMatrix::CompiledMatrix(unsigned rows, unsigned cols, const std::vector<Entry>& nonzeros,
                               const std::vector<GiNaC::symbol>& variables)
    : rows_(rows), cols_(cols) {
  std::vector<const Entry*> order;
  for (const Entry& e : nonzeros) {
    if (e.row >= rows || e.col >= cols) throw std::invalid_argument("compiled matrix entry out of range");
    if (!e.value.is_zero()) order.push_back(&e);
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const Entry* a, const Entry* b) { return a->col != b->col ? a->col < b->col : a->row < b->row; });
  for (const Entry* e : order) entries_.push_back({e->row, e->col, CompiledExpression(e->value, variables)});
}

void CompiledMatrix::evaluate(const double* values, double* out) const {
  std::fill(out, out + static_cast<std::size_t>(rows_) * cols_, 0.0);
  for (const Compiled& e : entries_) out[static_cast<std::size_t>(e.col) * rows_ + e.row] += e.value(values);
}

void CompiledMatrix::evaluate_nonzeros(const double* values, std::vector<Eigen::Triplet<double>>& out) const {
  out.clear();
  for (const Compiled& e : entries_)
    out.emplace_back(static_cast<int>(e.row), static_cast<int>(e.col), e.value(values));
}

std::vector<std::pair<unsigned, unsigned>> CompiledMatrix::structure() const {
  std::vector<std::pair<unsigned, unsigned>> out;
  out.reserve(entries_.size());
  for (const Compiled& e : entries_) out.emplace_back(e.row, e.col);
  return out;
}

}  // namespace pcdgen
