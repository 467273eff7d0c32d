#pragma once
// The in-memory result of one simulated run: what the HDF5 writer stores
// under /runs/<name> (docs/schema.md) and what the metrics read. One row per
// controller tick k (analysis/run_record.h). Joints and links are 0-based in
// the vectors' columns and 1-based in the stored indices (contact_link and
// events: 1..7, 0 = none).
#include <array>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "analysis/run_record.h"
#include "analysis/run_status.h"
#include "model/types.h"

namespace lwr {

// A run attribute: a scenario parameter or a metric.
using AttributeValue = std::variant<double, std::string, std::vector<double>>;

struct RunEvent {
  double t_s = 0.0;
  std::string kind;  // e.g. "contact_onset", "contact_loss", "saturation"
  int index = 0;     // link or joint, 1..7; 0 when none applies
  double value = 0.0;
};

struct RunResult {
  std::string name;
  RunStatus status;  // ok, or failed with a reason
  std::vector<std::pair<std::string, AttributeValue>> parameters;  // every scenario parameter, SI
  std::vector<std::pair<std::string, double>> metrics;             // NaN where not applicable
  std::vector<std::pair<std::string, std::string>> text_metrics;   // e.g. links_hit = "4,5"

  // Per tick: one std::vector per field of analysis/run_record.h, named as
  // the field (t, q, qd, q_meas, qd_meas, tau, ..., contact_link, mode), in
  // the units listed there. q_meas, qd_meas are empty with ideal sensors;
  // mode holds the values of Mode (model/mode.h).
#define LWR_RUN_RESULT_SERIES(name, type, ...) std::vector<type> name;
  LWR_RUN_RECORD_FIELDS(LWR_RUN_RESULT_SERIES)
#undef LWR_RUN_RESULT_SERIES

  std::vector<RunEvent> events;

  std::size_t numTicks() const { return t.size(); }
};

}  // namespace lwr
