#pragma once
// The generated header's view model: the flat data templates/system.hpp.mustache receives
// (names, numbers, settings as C++ values, the patterns, and every body of SystemBodies rendered
// to text over the agents or the edges where that is proved), with the keys it provides.
#include <kainjow/mustache.hpp>

#include <initializer_list>
#include <set>
#include <string>

#include "analysis/controller_plan.hpp"
#include "analysis/decomposition.hpp"
#include "emit/stored_patterns.hpp"
#include "emit/system_bodies.hpp"
#include "emit/system_emitter.hpp"
#include "emit/system_names.hpp"
#include "model/model.hpp"

namespace pcdgen {

// The template's data and the keys it provides (render_template checks every tag against them).
struct HeaderData {
  kainjow::mustache::data data;
  std::set<std::string> keys;
  void set(const std::string& key, const std::string& value);
  void set_list(const std::string& key, const kainjow::mustache::data& list,
                std::initializer_list<std::string> item_keys);
};

HeaderData header_view(const Model& model, const Decomposition& d, const ControllerPlan& plan,
                       const EmitOptions& options, const StoredPatterns& patterns, const SystemNames& names,
                       const SystemBodies& bodies);

}  // namespace pcdgen
