#pragma once
// Exact linear algebra over rational functions (with trig atoms): rank, dependent rows and null
// spaces, all with exact zero tests (symbolic/simplify.hpp). Matrices here are small blocks.
#include <ginac/ginac.h>

#include <vector>

namespace pcdgen {

// A coordinate held as an ex, as the symbol GiNaC's diff() takes.
inline const GiNaC::symbol& as_symbol(const GiNaC::ex& e) { return GiNaC::ex_to<GiNaC::symbol>(e); }

struct RowReduction {
  GiNaC::matrix reduced;                 // reduced row echelon form (pivot rows first)
  std::vector<unsigned> pivot_columns;   // one per independent row
  std::vector<unsigned> dependent_rows;  // original indices of rows that reduce to zero
};

// Gauss-Jordan elimination choosing, in each column, the smallest provably nonzero pivot. With
// `column_order`, columns are eliminated in that order (the pivot columns then come from it first).
RowReduction row_reduce(const GiNaC::matrix& a, const std::vector<unsigned>& column_order = {});

// A basis of {v : a v = 0} as the columns of the result (cols = a.cols() - rank), each column
// cleared of denominators and common factors, with a positive leading coefficient.
GiNaC::matrix null_space(const GiNaC::matrix& a);

// The same with the given pivot columns (one per row of a full-row-rank `a`, their minor nonzero):
// the free columns are the others, in order. Empty matrix if the pivots are not independent.
GiNaC::matrix null_space_with_pivots(const GiNaC::matrix& a, const std::vector<unsigned>& pivots);

// Entry-wise simplify() of a matrix.
GiNaC::matrix simplify_matrix(const GiNaC::matrix& m);
bool is_zero_matrix(const GiNaC::matrix& m);

// Time derivative of a matrix function of `coords`, along `rates`: sum_k dm/dq_k * rate_k.
GiNaC::matrix time_derivative(const GiNaC::matrix& m, const std::vector<GiNaC::ex>& coords,
                              const std::vector<GiNaC::ex>& rates);

GiNaC::matrix transpose(const GiNaC::matrix& m);
GiNaC::matrix block(const GiNaC::matrix& m, unsigned row0, unsigned col0, unsigned rows, unsigned cols);

}  // namespace pcdgen
