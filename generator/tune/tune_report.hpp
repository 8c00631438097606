#pragma once
// What `pcdgen tune` writes (docs/tuning.md): the best candidate as a spec fragment, the report
// (Markdown: method, before/after, validation, constraints, history), and the log of every
// candidate (JSON: its values, certification, rollouts' summary and every constraint check).
#include <nlohmann/json.hpp>
#include <string>

#include "model/model.hpp"
#include "tune/tune.hpp"

namespace pcdgen {

struct TuneReportContext {
  std::string controller;  // pbvc, pbsc, or pbvc,pbsc (joint)
  double quantile = 0.9;
  int runs = 0, validation_runs = 0, workers = 1;
  unsigned seed = 1;
  std::string plot_name;      // the history plot beside the report (empty: none)
  std::string command;        // the options that reproduce the result, for the fragment's comment
  std::string preamble;       // Markdown put before the settings (the switching sets compared), if any
  nlohmann::json extra;       // the log's "switching_sets" (the sets compared), if any
  std::string pbsc_fragment;  // YAML lines for the fragment's control.pbsc block (the chosen set), if any
};

std::string tune_fragment(const Model& model, const TuneResult& result, const TuneReportContext& context);
std::string tune_markdown(const Model& model, const TuneResult& result, const TuneReportContext& context);
nlohmann::json tune_log(const Model& model, const TuneResult& result, const TuneReportContext& context);
// The objective history as gnuplot data: candidate, objective (feasible) or NaN, best so far.
std::string tune_history_data(const TuneResult& result);
// gnuplot script: ARG1 data, ARG2 PNG, ARG3 title (sim/plot.hpp's convention).
std::string tune_history_script();

}  // namespace pcdgen
