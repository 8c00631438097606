#include "emit/cse.hpp"

#include <map>

#include "symbolic/canonical_order.hpp"

namespace pcdgen {
namespace {

using GiNaC::ex;

bool is_atom(const ex& e) {
  return GiNaC::is_a<GiNaC::symbol>(e) || GiNaC::is_a<GiNaC::numeric>(e) || GiNaC::is_a<GiNaC::constant>(e);
}

// An atom or minus an atom: nodes are shared up to sign, and -x is x up to sign (so negating a
// sum, which turns its term x into -x, does not change what is counted).
bool is_signed_atom(const ex& e) {
  if (is_atom(e)) return true;
  return GiNaC::is_a<GiNaC::mul>(e) && e.nops() == 2 && e.op(1).is_equal(-1) && is_atom(e.op(0));
}

// x^2 is cheap to print inline (x*x); it is not worth a temporary on its own. A repeated x^-1 or
// x^-2 is: a division costs as much as ten products, and 1/r_w shared by all the wheels of a
// formation is one division per evaluation instead of one per wheel.
bool is_trivial(const ex& e) {
  if (!GiNaC::is_a<GiNaC::power>(e)) return false;
  if (!is_atom(e.op(0)) || !GiNaC::is_a<GiNaC::numeric>(e.op(1))) return false;
  const GiNaC::numeric& exponent = GiNaC::ex_to<GiNaC::numeric>(e.op(1));
  return exponent.is_integer() && exponent.is_positive() && exponent <= 2;
}

class Eliminator {
 public:
  explicit Eliminator(std::string prefix) : prefix_(std::move(prefix)) {}

  // Nodes are counted and shared up to sign (by the canonical text of |e|): GiNaC keeps a sum
  // raised to a power as (m-d)^2 or (d-m)^2 by its hash order, so which nodes are "equal" must not
  // be GiNaC's notion, or the temporaries would change from run to run.
  void count(const ex& e) {
    if (is_signed_atom(e)) return;
    if (++counts_[order_.magnitude_text(e)] > 1) return;  // children of a repeated node are counted once
    for (std::size_t i = 0; i < e.nops(); ++i) count(e.op(i));
  }

  ex rewrite(const ex& e) {
    if (is_signed_atom(e)) return e;
    const std::string key = order_.magnitude_text(e);
    const int sign = order_.sign(e);  // e = sign * |e|
    const auto done = rewritten_.find(key);
    if (done != rewritten_.end()) return sign * done->second;
    ex rebuilt = e;
    if (e.nops() > 0) {
      // Children first in canonical order, so temporaries are numbered the same in every run
      // (map() below visits them in GiNaC's hash order and finds them all rewritten already).
      for (const ex& child : order_.operands(e)) rewrite(child);
      // Rebuild from rewritten children (map() keeps the node type and re-canonicalises).
      struct Rewriter : GiNaC::map_function {
        Eliminator* self;
        ex operator()(const ex& x) override { return self->rewrite(x); }
      } f;
      f.self = this;
      rebuilt = e.map(f);
    }
    const bool repeated = counts_[key] > 1 && !is_trivial(e);
    const bool call = GiNaC::is_a<GiNaC::function>(e);
    if (repeated || call) {
      GiNaC::symbol t(prefix_ + std::to_string(temporaries_.size()));
      temporaries_.push_back({t, sign * rebuilt});  // a temporary holds |e|
      rewritten_.emplace(key, t);
      return sign * t;
    }
    rewritten_.emplace(key, sign * rebuilt);
    return rebuilt;
  }

  std::vector<Temporary> take() { return std::move(temporaries_); }

 private:
  std::string prefix_;
  CanonicalOrder order_;
  std::map<std::string, int> counts_;    // by the canonical text of |node|
  std::map<std::string, ex> rewritten_;  // |node| over the temporaries
  std::vector<Temporary> temporaries_;
};

}  // namespace

CseResult eliminate_common_subexpressions(const std::vector<ex>& outputs, const std::string& prefix) {
  Eliminator e(prefix);
  for (const auto& o : outputs) e.count(o);
  CseResult result;
  for (const auto& o : outputs) result.outputs.push_back(e.rewrite(o));
  result.temporaries = e.take();
  return result;
}

}  // namespace pcdgen
