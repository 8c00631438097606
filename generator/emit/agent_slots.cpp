#include "emit/agent_slots.hpp"

#include <algorithm>

namespace pcdgen {

using GiNaC::ex;

Indexed AgentSlots::at(const Slot& slot, const std::string& variable) const {
  return at_variable(slot.first.first, slot.first.second, first.at(slot.first)[slot.second],
                     stride.at(slot.first)[slot.second], variable);
}

GiNaC::exmap AgentSlots::rename(int a0, int a) const {
  GiNaC::exmap to;
  for (const auto& [key, items] : of[static_cast<std::size_t>(a0)])
    for (std::size_t j = 0; j < items.size(); ++j) to[symbol(a0, {key, j})] = symbol(a, {key, j});
  return to;
}

GiNaC::exmap AgentSlots::rename(int a0, int b0, int a, int b) const {
  GiNaC::exmap to = rename(a0, a);
  for (const auto& [from, into] : rename(b0, b)) to[from] = into;
  return to;
}

std::optional<AgentSlots> agent_slots(const FunctionBody& body, const AgentOf& agent_of, int agents) {
  AgentSlots s;
  s.of.resize(static_cast<std::size_t>(agents));
  auto add = [&](const ex& symbol, const Indexed& source) {
    const auto it = agent_of.find(symbol);
    if (it == agent_of.end()) return true;
    const auto index = source.constant();
    if (!index || index->size() != 1 || source.element || it->second < 0 || it->second >= agents) return false;
    s.of[static_cast<std::size_t>(it->second)][{source.base, source.open}].emplace_back(*index, symbol);
    return true;
  };
  for (const auto& in : body.inputs)
    if (!add(in.symbol, in.source)) return std::nullopt;
  for (const auto& [symbol, name] : body.fixed_names)
    if (!add(symbol, name)) return std::nullopt;
  for (auto& groups : s.of)
    for (auto& [key, items] : groups)
      std::sort(items.begin(), items.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  for (int k = 1; k < agents; ++k) {
    const auto &g0 = s.of[0], &gk = s.of[static_cast<std::size_t>(k)];
    if (g0.size() != gk.size()) return std::nullopt;
    for (auto i0 = g0.begin(), ik = gk.begin(); i0 != g0.end(); ++i0, ++ik)
      if (i0->first != ik->first || i0->second.size() != ik->second.size()) return std::nullopt;
  }
  for (const auto& [key, items] : s.of[0])
    for (std::size_t j = 0; j < items.size(); ++j) {
      std::vector<Index> at;
      for (const auto& groups : s.of) at.push_back(groups.at(key)[j].first);
      const auto stride = affine_stride(at);
      if (!stride) return std::nullopt;
      s.first[key].push_back(at[0]);
      s.stride[key].push_back(*stride);
    }
  for (int k = 0; k < agents; ++k)
    for (const auto& [key, items] : s.of[static_cast<std::size_t>(k)])
      for (std::size_t j = 0; j < items.size(); ++j) s.where[items[j].second] = {k, {key, j}};
  return s;
}

}  // namespace pcdgen
