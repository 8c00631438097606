#include "report/markdown_report.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "io/text.hpp"
#include "report/expression_format.hpp"
#include "report/markdown_text.hpp"
#include "report/zero_set_format.hpp"

namespace pcdgen {
namespace {

std::string code(const GiNaC::ex& e) { return "`" + math_text(e) + "`"; }

// Small matrices as tables; large ones as their nonzero entries (the JSON report has all).
std::string matrix_md(const std::string& name, const GiNaC::matrix& m, const std::vector<std::string>& row_names,
                      const std::vector<std::string>& col_names) {
  std::string out = fmt::format("**{}** ({} × {})\n\n", name, m.rows(), m.cols());
  if (m.rows() == 0 || m.cols() == 0) return out + "(empty)\n\n";
  if (m.rows() <= 8 && m.cols() <= 6) {
    out += "| |";
    for (unsigned j = 0; j < m.cols(); ++j)
      out += " " + (j < col_names.size() ? col_names[j] : std::to_string(j + 1)) + " |";
    out += "\n|---|";
    for (unsigned j = 0; j < m.cols(); ++j) out += "---|";
    out += "\n";
    for (unsigned i = 0; i < m.rows(); ++i) {
      out += "| " + (i < row_names.size() ? row_names[i] : std::to_string(i + 1)) + " |";
      for (unsigned j = 0; j < m.cols(); ++j) out += " " + code(m(i, j)) + " |";
      out += "\n";
    }
    return out + "\n";
  }
  unsigned nonzero = 0, shown = 0;
  std::string list;
  for (unsigned i = 0; i < m.rows(); ++i)
    for (unsigned j = 0; j < m.cols(); ++j) {
      if (m(i, j).is_zero()) continue;
      ++nonzero;
      if (shown < 48) {
        ++shown;
        list += fmt::format("- [{}, {}] = {}\n", i < row_names.size() ? row_names[i] : std::to_string(i + 1),
                            j < col_names.size() ? col_names[j] : std::to_string(j + 1), code(m(i, j)));
      }
    }
  out += fmt::format("{} nonzero entries of {}", nonzero, m.rows() * m.cols());
  if (shown < nonzero) out += fmt::format(" (first {} shown; the JSON report lists all)", shown);
  return out + ":\n\n" + list + "\n";
}

std::vector<std::string> labels(const std::vector<NamedSymbol>& a, const std::vector<NamedSymbol>& b = {}) {
  std::vector<std::string> out;
  for (const auto& s : a) out.push_back(s.name);
  for (const auto& s : b) out.push_back(s.name);
  return out;
}

std::vector<std::string> numbered(const std::string& prefix, unsigned count, unsigned from = 1) {
  std::vector<std::string> out;
  for (unsigned i = 0; i < count; ++i) out.push_back(prefix + std::to_string(from + i));
  return out;
}

// One row per claim; below the table, the witness of each refuted claim, the undecided step and the
// 50-digit evidence of each claim not decided, then every listed failure.
std::string claims_table(const std::vector<Claim>& claims) {
  std::string out = "| claim | holds | symbolic | numeric | method |\n|---|---|---|---|---|\n";
  for (const auto& c : claims) {
    out +=
        fmt::format("| {} | {} | {} | {} at {} points (residual {:.1e}) | {} |\n", c.statement, verdict_mark(c.holds()),
                    verdict_text(c.symbolic), c.numeric ? "holds" : "**fails**", c.samples, c.residual, c.method);
  }
  for (const auto& c : claims) {
    if (c.witness)
      out +=
          fmt::format("\n- {}: refuted by the witness `{}` = {} at {} ({})", c.id, c.witness->entry, c.witness->value,
                      c.witness->point, c.witness->exact ? "exact rational arithmetic" : "CLN at 50 and 100 digits");
    if (c.symbolic == Verdict::not_decided)
      out += fmt::format("\n- {}: not decided: {}; {}", c.id, c.undecided, c.evidence);
    if (!c.at_parameter_values.empty())
      out += fmt::format("\n- {}: holds at the spec's parameter values, not for every value: {} vanish only there",
                         c.id, joined(c.at_parameter_values));
  }
  for (const auto& c : claims)
    for (const auto& f : c.failures) out += fmt::format("\n- {}: {}", c.id, f);
  return out + "\n\n";
}

// Where the chosen Ds is proved a basis, block by block, and its degeneracy set where it is not.
std::string basis_validity_markdown(const Decomposition& d) {
  std::string md = "Ds is a basis (full column rank) ";
  std::vector<std::string> parts;
  const bool alike = std::all_of(d.basis_reason.begin(), d.basis_reason.end(),
                                 [&](const std::string& r) { return r == d.basis_reason[0]; });
  for (std::size_t i = 0; i < d.basis_validity.size(); ++i) {
    const std::string block = alike && d.blocks.size() > 1 ? fmt::format("in each of the {} blocks: ", d.blocks.size())
                              : d.blocks.size() > 1        ? fmt::format("block {}: ", i + 1)
                                                           : "";
    parts.push_back(block + validity_text(d.basis_validity[i]) + " (" + d.basis_reason[i] + ")");
    if (alike) break;
  }
  for (std::size_t i = 0; i < parts.size(); ++i) md += (i ? "; " : "") + parts[i];
  md += ".\n\n";
  if (!d.basis_degeneracy.empty()) {
    const std::string cell = zero_sets_cell(d.basis_degeneracy);
    md += cell == "none" ? "Basis-degeneracy set (Ds loses rank although As does not): none.\n\n"
                         : "**Basis-degeneracy set** (Ds loses rank although As does not): " + cell + ".\n\n" +
                               zero_sets_details("basis degeneracy", d.basis_degeneracy) + "\n";
  }
  return md;
}

}  // namespace

std::string analysis_markdown(const Model& model, const Decomposition& d, const std::string& spec_hash) {
  std::string md = fmt::format("# pcdgen analysis: {}\n\n", model.system);
  if (!model.description.empty()) md += markdown_text(model.description) + "\n\n";
  md += fmt::format("Spec {} (hash `{}`), pcdgen {}.\n\n", markdown_code(model.file), spec_hash, PCDGEN_VERSION);

  std::string why;
  const Truth applies = d.theorems_2_3_apply(&why);
  md += "## Verdict\n\n| check | result |\n|---|---|\n";
  md += fmt::format("| Structure of Sec. II (M(r), As(r) acting on s, full rank) | {} |\n",
                    verdict_mark(d.structure_ok()));
  md += fmt::format("| Lemma 1: M2ᵀDs = 0, so β = 0 (no geometric phase) | {} |\n", verdict_mark(d.beta_verdict));
  md += fmt::format("| Prop. 1 (Hs, Hr SPD; Ḣ − 2Q skew; Qsr = −Qrsᵀ) | {} |\n", verdict_mark(d.prop1_holds()));
  md += fmt::format("| Ds is a basis wherever As has full row rank (in the bounds) | {} |\n",
                    verdict_mark(d.basis_valid()));
  md += fmt::format("| Passive configuration decomposition; Theorems 2 and 3 apply | {} |\n\n", verdict_mark(applies));
  if (applies != Truth::yes) md += "Theorems 2 and 3: " + why + ".\n\n";
  if (d.beta_verdict == Truth::no) {
    md +=
        "β ≠ 0: the system has a geometric phase from r to s (eq. 13). It still decomposes as in (9)-(10) "
        "with Prop. 1, but not into S and R, so the PBVC and PBSC results (Theorems 2 and 3) do not apply. "
        "Entries of M2ᵀDs proved nonzero (each with its witness point):\n\n";
    for (const auto& f : d.beta_nonzero) md += "- `" + finding_text(f) + "`\n";
    md += "\n";
  }
  if (d.beta_verdict == Truth::yes && !d.beta_at_parameter_values.empty())
    md += "β = 0 at the spec's parameter values, not for every value: " + joined(d.beta_at_parameter_values) +
          " vanish only there. Changing a parameter can give the system a geometric phase.\n\n";
  if (!d.beta_undecided.empty()) {
    md += "Entries of M2ᵀDs neither proved zero nor refuted at a rational point:\n\n";
    for (const auto& f : d.beta_undecided) md += "- `" + finding_text(f) + "`\n";
    md += "\n";
  }

  md += "## System\n\n";
  md += fmt::format("n = {} coordinates: s ∈ ℝ^{} (constrained), r ∈ ℝ^{} (shape); p = {} constraint rows; νs ∈ ℝ^{}.",
                    model.n(), model.ns(), model.nr(), model.p(), d.Ds.cols());
  if (model.agent_count > 0)
    md += fmt::format(" {} stacked agents (s = [s1; …; sN], r = [r1; …; rN]).", model.agent_count);
  md += "\n\n| coordinate | kind | velocity | bounds |\n|---|---|---|---|\n";
  for (unsigned i = 0; i < model.ns(); ++i) md += fmt::format("| {} | s | {} | |\n", model.s[i].name, model.ds[i].name);
  for (unsigned i = 0; i < model.nr(); ++i)
    md += fmt::format("| {} | r | {} | {} |\n", model.r[i].name, model.dr[i].name,
                      model.r_bounded[i]
                          ? fmt::format("[{:.4g}, {:.4g}]", model.r_bounds[i].first, model.r_bounds[i].second)
                          : std::string("(none; samples in [-π, π])"));
  md += "\n| parameter | value | unit | description |\n|---|---|---|---|\n";
  for (const auto& p : model.parameters)
    md += fmt::format("| {} | {} | {} | {} |\n", p.name.name, p.value, markdown_text(p.unit),
                      markdown_text(p.description));
  md += "\n";
  if (!model.inputs.empty()) {
    md += "Inputs: ";
    for (std::size_t i = 0; i < model.inputs.size(); ++i) md += (i ? ", " : "") + ("`" + model.inputs[i].name + "`");
    md += "\n\n";
  }
  const auto q_names = labels(model.s, model.r);
  md += matrix_md("τ(q, u)", model.tau, q_names, {"τ"});
  if (!model.V.is_zero()) md += "Potential energy V(q) = " + code(model.V) + "\n\n";

  md += "## Inertia and Coriolis (eqs. 2, 8)\n\n";
  md += matrix_md("M(r)", model.M, q_names, q_names);
  md += matrix_md("C(r, q̇) (Christoffel symbols)", d.C, q_names, q_names);
  md += "det M per independent block (M degenerates where it vanishes):\n\n";
  for (std::size_t i = 0; i < d.blocks.size() && i < 8; ++i) md += "- " + code(d.det_M[i]) + "\n";
  if (d.blocks.size() > 8) md += fmt::format("- … ({} blocks in all)\n", d.blocks.size());
  md += "\n";

  md += "## Constraint and null space (eqs. 3-5)\n\n";
  md += matrix_md("As(r)", model.constraint_s, numbered("row ", model.p()), labels(model.s));
  md += matrix_md("Ds(r)", d.Ds, labels(model.s), numbered("νs", d.Ds.cols()));
  md += d.normalized ? "Basis: orthonormalised, DsᵀDs = I.\n\n"
                     : "Basis: the exact null space of As with denominators and common factors cleared (not "
                       "normalised). β, Hr, Qr and κs do not depend on this choice; Hs, Qs, Qsr, Qrs and νs do. "
                       "`--normalize` gives DsᵀDs = I.\n\n";
  md += basis_validity_markdown(d);

  md += "## Geometric phase (eq. 7, Lemma 1)\n\n";
  md += matrix_md("M2ᵀDs", d.M2tDs, labels(model.r), numbered("νs", d.Ds.cols()));
  md += matrix_md("β(r)", d.beta, labels(model.s), labels(model.r));

  md += "## Decomposed dynamics (eqs. 6, 9-11)\n\n";
  std::vector<std::string> S_cols = numbered("νs", d.Ds.cols());
  for (const auto& r : model.dr) S_cols.push_back(r.name);
  md += matrix_md("S(r)", d.S, q_names, S_cols);
  const auto nu = numbered("νs", d.Hs.rows());
  md += matrix_md("Hs(r)", d.Hs, nu, nu);
  md += matrix_md("Hr(r)", d.Hr, labels(model.r), labels(model.r));
  md += matrix_md("Qs(r, q̇)", d.Qs, nu, nu);
  md += matrix_md("Qsr(r, q̇)", d.Qsr, nu, labels(model.r));
  md += matrix_md("Qrs(r, q̇)", d.Qrs, labels(model.r), nu);
  md += matrix_md("Qr(r, q̇)", d.Qr, labels(model.r), labels(model.r));

  md +=
      "## Checks\n\nEvery symbolic claim is an exact zero test (trigonometric identities included); each is "
      "checked again numerically at sample points (parameters at their defaults, r within its bounds).\n\n";
  md += "### Structure (Sec. II)\n\n" + claims_table(d.structure);
  md += "### Lemma 1\n\n" + claims_table({d.lemma1});
  md += "### Proposition 1\n\n" + claims_table(d.prop1);

  const ControlGoal& c = model.control;
  if (c.present) {
    md += "## Control goal\n\n";
    std::string target;
    for (unsigned i = 0; i < model.n(); ++i)
      if (c.target_given[i])
        target += (target.empty() ? "" : ", ") + model.coordinate_name(i) + " = " + math_text(c.target[i]);
    md += "- target q_d: " + (target.empty() ? std::string("(none: s floats, as in a formation)") : target) + "\n";
    md += "- navigation potential ϕs(s) (" + c.phi_s_origin + "): " + code(c.phi_s) + "\n";
    std::string gains;
    for (const auto& g : c.gains) gains += (gains.empty() ? "" : ", ") + fmt::format("{} = {}", g.name.name, g.value);
    if (!gains.empty()) md += "- gains: " + gains + "\n";
    if (!c.pbvc_profile.empty()) {
      md += "- PBVC profile r_o(t):";
      for (unsigned i = 0; i < model.nr() && i < 8; ++i) md += " " + model.r[i].name + " = " + code(c.pbvc_profile[i]);
      md += "\n";
    }
    if (!c.pbsc_switching.empty())
      md += fmt::format("- PBSC switching set: {} configurations\n", c.pbsc_switching.size());
    md += "\n";
  }
  return md;
}

std::string controllability_markdown(const Model& model, const Decomposition& d, const Controllability& c,
                                     const Excitation& e) {
  std::string md = "## Controllability (Sec. IV-C)\n\n";
  md +=
      "Generic ranks proved by exact row reduction. A singular set is where a span loses full rank: the "
      "common zeros of all its maximal minors, decomposed exactly into components (Singular, with "
      "sin² + cos² = 1 per angle, at the spec's parameter values) and each checked numerically below. "
      "Orders past the first whose span never drops rank are not listed.\n\n"
      "| test | rank | controllable | depth | growth | singular set |\n|---|---|---|---|---|---|\n";
  std::string details;
  auto row = [&](const char* name, const char* short_name, const RankCondition& r) {
    std::string growth, singular;
    for (std::size_t k = 0; k < r.growth.size(); ++k) {
      growth += (k ? ", " : "") + std::to_string(r.growth[k]);
      const std::string cell = zero_sets_cell(r.singular_set[k]);
      if (cell != "none") singular += fmt::format("order {}: {}. ", k, cell);
      details += zero_sets_details(fmt::format("{}, order {}", short_name, k), r.singular_set[k]);
    }
    if (singular.empty()) singular = "none";
    md += fmt::format("| {} | {} / {} | {} | {} | {} | {} |\n", name, r.rank, r.dimension, verdict_mark(r.controllable),
                      r.depth, growth, singular);
  };
  row(d.beta_zero()                 ? "Lemma 3: rank D̄s(r) = dim S (eq. 31)"
      : d.beta_verdict == Truth::no ? "Lemma 3 (does not apply: β ≠ 0)"
                                    : "Lemma 3 (not established: β = 0 not decided)",
      "Lemma 3", c.lemma3);
  row("Chow: rank of the Lie closure of span S(r) = n (eq. 29)", "Chow", c.chow);
  details += zero_sets_details("constraint rank drop", c.constraint_singular_set);
  if (!details.empty()) md += "\nSingular sets, component by component:\n\n" + details;
  md += fmt::format("\nLemma 3 and Chow {}.\n", c.agree ? "agree" : "**disagree**");
  // The second proof: a nonzero maximal minor in exact rational arithmetic.
  auto certificates = [&](const char* name, const RankCondition& r) {
    for (std::size_t k = 0; k < r.certificates.size(); ++k) {
      const RankCertificate& cert = r.certificates[k];
      const std::string block = r.certificates.size() > 1 ? fmt::format(" (block {})", k + 1) : "";
      if (!cert.found) {
        md += fmt::format("\n- {}{}: no rational-point certificate ({}).", name, block, cert.reason);
        continue;
      }
      std::string rows, vectors;
      for (std::size_t i = 0; i < cert.rows.size() && i < 8; ++i) {
        rows += (i ? ", " : "") + r.certificate_rows[k][i];
        vectors += (i ? ", " : "") + std::to_string(cert.vectors[i] + 1);
      }
      if (cert.rows.size() > 8) rows += ", ...", vectors += ", ...";
      md += fmt::format("\n- {}{}: {}the {}×{} minor on ({}) of vectors ({}) is {} at {}.", name, block,
                        cert.certifies() ? "" : "**does not certify the rank:** ", cert.claimed, cert.claimed, rows,
                        vectors, cert.minor, cert.point);
    }
  };
  md += "\nExact rational-point certificates (a nonzero maximal minor, evaluated in rational arithmetic):\n";
  certificates("Lemma 3", c.lemma3);
  certificates("Chow", c.chow);
  md += "\n";
  for (const auto& w : c.lemma3.invariant_directions) md += "\n- " + w;
  std::string degenerate;
  for (std::size_t i = 0; i < d.det_M.size() && i < 8; ++i) degenerate += (i ? ", " : "") + code(d.det_M[i]);
  md += "\nBeside the rank verdict: M degenerates where det M vanishes (" + degenerate + "); the constraint ";
  const std::string constraint = zero_sets_cell(c.constraint_singular_set);
  md += constraint == "none" ? "keeps full row rank for every r.\n\n" : "loses row rank where " + constraint + ".\n\n";
  const bool weighted =
      (e.switching_set.evaluated && e.switching_set.weighted) || (e.profile.evaluated && e.profile.weighted);
  md += weighted ? "Excitation (Theorem 4 with the spec's quadratic ϕs: λ_min of Σ K Ds Dsᵀ K on range K):\n\n"
                 : "Excitation (Theorem 4; ϕs is not quadratic, so the Gramian Σ Ds Dsᵀ is unweighted and the "
                   "separation distance of the suggested design says the rest):\n\n";
  auto line = [&](const char* what, const ExcitationMargin& m) {
    if (!m.evaluated) return fmt::format("- {}: not evaluated ({})\n", what, m.reason);
    return fmt::format("- {}: margin {:.4g} on {} directions; condition {} {}\n", what, m.margin, m.dimension,
                       std::string(what).find("switching") != std::string::npos ? "(28)" : "(23)",
                       m.full_rank ? "holds" : "**fails**");
  };
  md += line("PBSC switching set", e.switching_set);
  md += line(fmt::format("PBVC profile, averaged over {} s", e.profile_window).c_str(), e.profile) + "\n";
  (void)model;
  return md;
}

}  // namespace pcdgen
