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

// A model file a run used (docs/schema.md, "Model files"): the path as given
// (model.file or model.controller_file; the shipped file's path when empty),
// its text as parsed and the text's SHA-256. The writer stores each text
// once per output file, under /model_files/<sha256>.
struct ModelFileUse {
  std::string path;
  std::string sha256;
  std::string content;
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

  // The plant's model file, then the controller's (the same file twice when
  // they are one); the run attributes model.file_sha256 and
  // model.controller_file_sha256 name them.
  std::vector<ModelFileUse> model_files;

  std::size_t numTicks() const { return t.size(); }
};

}  // namespace lwr
