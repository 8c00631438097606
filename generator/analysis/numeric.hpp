#pragma once
// Numeric evaluation of symbolic matrices at sample points: the second, independent check of
// every symbolic claim, and the positive-definiteness test of M, Hs and Hr.
#include <ginac/ginac.h>

#include <Eigen/Dense>
#include <random>
#include <string>
#include <vector>

#include "model/model.hpp"

namespace pcdgen {

// A point (q, q̇, u) with parameters at their defaults; r inside its bounds.
struct SamplePoint {
  GiNaC::exmap values;
  std::string describe_r(const Model& model) const;  // "theta = 0.81, l = 1.2"
  std::vector<double> r;
};

class Sampler {
 public:
  explicit Sampler(const Model& model, unsigned seed = 20170101u);
  SamplePoint next();

 private:
  const Model& model_;
  std::mt19937 rng_;
  GiNaC::exmap parameters_;
};

// Throws std::runtime_error naming the entry if it does not evaluate to a finite real.
Eigen::MatrixXd evaluate(const GiNaC::matrix& m, const GiNaC::exmap& at);
double evaluate(const GiNaC::ex& e, const GiNaC::exmap& at);

// Symmetric A (entries in the model's symbols) positive definite at the point, by LDLᵀ with CLN
// at 60 digits: every pivot above 1e-40 times the largest diagonal entry. For the matrices whose
// double eigenvalues are too close to zero, relative to the largest, to tell the sign.
bool positive_definite_precisely(const GiNaC::matrix& A, const GiNaC::exmap& at);

}  // namespace pcdgen
