// exam_: systems that are not in the paper (tests/analysis/specs/new_systems), each with verdicts
// derived by hand in expected.md and written to expected.json: the null-space basis, the exact
// singular sets (components, dimensions, real points), Lemma 3, Chow and Lemma 1.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "analysis/controllability.hpp"
#include "analysis/front_half.hpp"
#include "analysis/numeric.hpp"
#include "spec/diagnostic.hpp"

namespace pcdgen {
namespace {

const std::string corpus = std::string(PCDGEN_SOURCE_DIR) + "/tests/analysis/specs/new_systems/";

nlohmann::json expected() {
  std::ifstream in(corpus + "expected.json");
  return nlohmann::json::parse(in);
}

// An equation "lhs = rhs" as the expression lhs − rhs in the model's symbols (pi is π).
GiNaC::ex equation(const Model& model, const std::string& text) {
  GiNaC::symtab table;
  for (const auto& r : model.r) table[r.name] = r.symbol;
  table["pi"] = GiNaC::Pi;
  GiNaC::parser reader(table, true);
  const auto eq = text.find('=');
  return (reader(text.substr(0, eq)) - reader(text.substr(eq + 1))).expand();
}

// Two equations agree when they differ by a nonzero constant factor (r1 - r2 = 0 is -r2 + r1 = 0).
bool same_equation(const GiNaC::ex& a, const GiNaC::ex& b) {
  if (a.is_zero() || b.is_zero()) return a.is_zero() && b.is_zero();
  const GiNaC::ex ratio = GiNaC::normal(a / b);
  return GiNaC::is_a<GiNaC::numeric>(ratio);
}

struct Component {
  std::vector<GiNaC::ex> equations;
  int dimension = 0;
  std::size_t real_points = 0;
  std::string text;
};

bool same_component(const Component& a, const Component& b) {
  if (a.dimension != b.dimension || a.equations.size() != b.equations.size()) return false;
  for (const auto& e : a.equations)
    if (std::none_of(b.equations.begin(), b.equations.end(), [&](const GiNaC::ex& f) { return same_equation(e, f); }))
      return false;
  return true;
}

std::string show(const std::vector<Component>& components) {
  std::string out;
  for (const auto& c : components) out += "{" + c.text + "; dim " + std::to_string(c.dimension) + "} ";
  return out.empty() ? "none" : out;
}

void expect_sets(const Model& model, const std::string& what, const std::vector<ZeroSet>& sets,
                 const nlohmann::json& components) {
  std::vector<Component> got, want;
  for (const auto& z : sets) {
    EXPECT_NE(z.status, ZeroSetStatus::not_computed) << what << ": " << z.reason;
    for (const auto& c : z.components) {
      Component k{{}, c.dimension, c.real_points.size(), ""};
      for (const auto& e : c.equations) k.equations.push_back(equation(model, e)), k.text += e + "; ";
      got.push_back(k);
      EXPECT_TRUE(c.confirmed) << what << ": " << k.text << c.check;
    }
  }
  for (const auto& c : components) {
    Component k{{}, c["dimension"].get<int>(), c["real_points"].size(), ""};
    for (const auto& e : c["equations"])
      k.equations.push_back(equation(model, e.get<std::string>())), k.text += e.get<std::string>() + "; ";
    want.push_back(k);
  }
  ASSERT_EQ(got.size(), want.size()) << what << ": got " << show(got) << ", expected " << show(want);
  for (const auto& w : want) {
    const auto it = std::find_if(got.begin(), got.end(), [&](const Component& g) { return same_component(g, w); });
    ASSERT_NE(it, got.end()) << what << ": " << w.text << " missing; got " << show(got);
    if (w.dimension == 0) {
      EXPECT_EQ(it->real_points, w.real_points) << what << ": real points of " << w.text;
    }
  }
}

// Ds has full column rank at points inside the bounds, independently of the report's verdict.
void expect_full_column_rank(const Model& model, const Decomposition& d) {
  Sampler sampler(model, 7u);
  for (int k = 0; k < 20; ++k) {
    const SamplePoint at = sampler.next();
    const Eigen::MatrixXd Ds = evaluate(d.Ds, at.values);
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(Ds).singularValues();
    EXPECT_GT(sv(sv.size() - 1), 1e-6 * sv(0)) << model.system << " at " << at.describe_r(model);
  }
}

class NewSystem : public ::testing::TestWithParam<std::string> {};

TEST_P(NewSystem, MatchesTheHandDerivedVerdicts) {
  const std::string file = GetParam();
  const nlohmann::json want = expected().at(file);
  if (!want["error"].is_null()) {
    try {
      front_half(corpus + file, FrontHalfOptions::analysis());
      FAIL() << file << ": expected an error";
    } catch (const SpecErrors& e) {
      ASSERT_FALSE(e.errors().empty());
      EXPECT_EQ(e.errors()[0].where().line, want["error"]["line"].get<int>());
      EXPECT_NE(std::string(e.what()).find(want["error"]["contains"].get<std::string>()), std::string::npos)
          << e.what();
    }
    return;
  }
  const FrontHalf f = front_half(corpus + file, FrontHalfOptions::analysis());
  const Model& model = f.model;
  const Decomposition& d = f.decomposition;
  const Controllability c = analyse_controllability(model, d);
  EXPECT_EQ(model.ns(), want["ns"].get<unsigned>());
  EXPECT_EQ(model.nr(), want["nr"].get<unsigned>());
  EXPECT_EQ(model.p(), want["p"].get<unsigned>());
  EXPECT_EQ(d.Ds.cols(), want["Ds_columns"].get<unsigned>());
  EXPECT_EQ(d.beta_verdict, want["beta_zero"].get<bool>() ? Truth::yes : Truth::no);
  expect_sets(model, file + " constraint", c.constraint_singular_set, want["constraint_rank_drop"]);
  for (const char* test : {"lemma3", "chow"}) {
    const RankCondition& r = std::string(test) == "lemma3" ? c.lemma3 : c.chow;
    const auto& w = want[test];
    EXPECT_EQ(r.rank, w["rank"].get<unsigned>()) << file << " " << test;
    EXPECT_EQ(r.dimension, w["dimension"].get<unsigned>()) << file << " " << test;
    EXPECT_EQ(r.controllable, w["controllable"].get<bool>()) << file << " " << test;
    EXPECT_EQ(r.depth, w["depth"].get<unsigned>()) << file << " " << test;
    if (r.controllable) expect_sets(model, file + " " + test + " (last order)", r.singular_set.back(), w["singular"]);
  }
  if (want["basis_valid_everywhere"].get<bool>()) {
    EXPECT_EQ(d.basis_valid(), Truth::yes) << file;
    expect_full_column_rank(model, d);
  } else {
    EXPECT_EQ(d.basis_valid(), Truth::no) << file;
    bool any = false;
    for (const auto& z : d.basis_degeneracy) any |= !z.components.empty();
    EXPECT_TRUE(any) << file << ": the basis-degeneracy set must be reported";
  }
}

std::vector<std::string> corpus_files() {
  std::vector<std::string> out;
  const nlohmann::json all = expected();
  for (const auto& [file, value] : all.items()) out.push_back(file);
  return out;
}

INSTANTIATE_TEST_SUITE_P(Corpus, NewSystem, ::testing::ValuesIn(corpus_files()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param.substr(0, info.param.find('.'));
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(NewSystems, CorpusHasTheCasesTheIssueAsksFor) { EXPECT_GE(corpus_files().size(), 10u); }

// The naive pivot (on u) degenerates at u = 0; the chosen basis must not, although it is the very
// point where the default choice fails.
TEST(NullSpaceBasis, NaivePivotIsAvoidedAndDsHasFullRankWhereTheNaiveBasisDegenerates) {
  const FrontHalf f = front_half(corpus + "naive_pivot.yaml", FrontHalfOptions::analysis());
  const Model& model = f.model;
  const Decomposition& d = f.decomposition;
  ASSERT_EQ(d.Ds.cols(), 2u);
  GiNaC::exmap at = model.parameter_values();
  at[model.r[0].symbol] = 0;
  const Eigen::MatrixXd Ds = evaluate(d.Ds, at);
  EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(Ds).rank(), 2);
  EXPECT_EQ(d.basis_validity[0], BasisValidity::everywhere) << d.basis_reason[0];
  EXPECT_TRUE(d.basis_degeneracy.empty());
}

// Every single elimination of u·dx + (u−1)·dy + (u+1)·dz divides by a coefficient that vanishes
// in the bounds (u = 0, 1, −1). A basis valid for every u exists; the chosen one must be one: it
// annihilates the row exactly, and its Gram determinant (the sum of its squared maximal minors,
// Cauchy–Binet) is positive at exact rational points across and far beyond the bounds, including
// the three points where the pivot bases degenerate.
TEST(NullSpaceBasis, CombinedBasisIsValidWhereEverySinglePivotBasisDegenerates) {
  const FrontHalf f = front_half(corpus + "no_single_pivot.yaml", FrontHalfOptions::analysis());
  const Model& model = f.model;
  const Decomposition& d = f.decomposition;
  ASSERT_EQ(d.Ds.rows(), 3u);
  ASSERT_EQ(d.Ds.cols(), 2u);
  EXPECT_EQ(d.basis_validity[0], BasisValidity::everywhere) << d.basis_reason[0];
  EXPECT_EQ(d.basis_valid(), Truth::yes);
  const GiNaC::ex u = model.r[0].symbol;
  for (unsigned j = 0; j < 2; ++j)
    EXPECT_TRUE(GiNaC::normal(u * d.Ds(0, j) + (u - 1) * d.Ds(1, j) + (u + 1) * d.Ds(2, j)).is_zero()) << j;
  const GiNaC::matrix gram = d.Ds.transpose().mul(d.Ds);
  std::vector<GiNaC::numeric> points{-100, -10, 10, 100};
  for (int k = -16; k <= 16; ++k) points.push_back(GiNaC::numeric(k, 8));
  for (const GiNaC::numeric& at : points) {
    const GiNaC::ex value = GiNaC::normal(gram.determinant().subs(u == at));
    ASSERT_TRUE(GiNaC::is_a<GiNaC::numeric>(value)) << value;
    EXPECT_TRUE(GiNaC::ex_to<GiNaC::numeric>(value).is_positive()) << "u = " << at << ": " << value;
  }
}

}  // namespace
}  // namespace pcdgen
