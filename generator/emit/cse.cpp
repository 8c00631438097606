#include "emit/cse.hpp"

#include <map>

namespace pcdgen {
namespace {

using GiNaC::ex;

bool is_atom(const ex& e) {
  return GiNaC::is_a<GiNaC::symbol>(e) || GiNaC::is_a<GiNaC::numeric>(e) || GiNaC::is_a<GiNaC::constant>(e);
}

// x^2 and x^-1 are cheap to print inline; they are not worth a temporary on their own.
bool is_trivial(const ex& e) {
  if (!GiNaC::is_a<GiNaC::power>(e)) return false;
  return is_atom(e.op(0)) && GiNaC::is_a<GiNaC::numeric>(e.op(1)) &&
         GiNaC::ex_to<GiNaC::numeric>(e.op(1)).is_integer() && GiNaC::abs(GiNaC::ex_to<GiNaC::numeric>(e.op(1))) <= 2;
}

class Eliminator {
 public:
  explicit Eliminator(std::string prefix) : prefix_(std::move(prefix)) {}

  void count(const ex& e) {
    if (is_atom(e)) return;
    if (++counts_[e] > 1) return;  // children of a repeated node are counted once
    for (std::size_t i = 0; i < e.nops(); ++i) count(e.op(i));
  }

  ex rewrite(const ex& e) {
    if (is_atom(e)) return e;
    const auto done = rewritten_.find(e);
    if (done != rewritten_.end()) return done->second;
    ex rebuilt = e;
    if (e.nops() > 0) {
      GiNaC::exmap children;
      // Rebuild from rewritten children (map() keeps the node type and re-canonicalises).
      struct Rewriter : GiNaC::map_function {
        Eliminator* self;
        ex operator()(const ex& x) override { return self->rewrite(x); }
      } f;
      f.self = this;
      rebuilt = e.map(f);
    }
    const bool repeated = counts_[e] > 1 && !is_trivial(e);
    const bool call = GiNaC::is_a<GiNaC::function>(e);
    ex result = rebuilt;
    if (repeated || call) {
      GiNaC::symbol t(prefix_ + std::to_string(temporaries_.size()));
      temporaries_.push_back({t, rebuilt});
      result = t;
    }
    rewritten_.emplace(e, result);
    return result;
  }

  std::vector<Temporary> take() { return std::move(temporaries_); }

 private:
  std::string prefix_;
  std::map<ex, int, GiNaC::ex_is_less> counts_;
  std::map<ex, ex, GiNaC::ex_is_less> rewritten_;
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
