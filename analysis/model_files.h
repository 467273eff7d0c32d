#pragma once
// A run's model files (docs/schema.md, "Model files"): what the writer needs
// to store each file's text once per output file and the run attributes that
// name them by hash. Filled by the runner from the parameters it loaded.
#include "analysis/run_result.h"
#include "model/lwr_parameters.h"

namespace lwr {

// Run attributes (not options: docs/schema.md lists them).
inline constexpr const char* kModelFileHashAttribute = "model.file_sha256";
inline constexpr const char* kControllerFileHashAttribute = "model.controller_file_sha256";
// The plant's URDF (model.robot; "" for a YAML model file).
inline constexpr const char* kUrdfHashAttribute = "model.urdf_sha256";
// The robot's defaults file the scenario was built on (model.robot's NAME.ini; "" none).
inline constexpr const char* kRobotDefaultsHashAttribute = "model.robot_defaults_sha256";

// Records the plant's and the controller's model files in `run`: model_files
// and the three hash attributes (appended to run.parameters). A URDF robot's
// model file is its side file, and its URDF is a model file too (the
// controller's is the plant's unless model.controller_file names a YAML file).
inline void recordModelFiles(RunResult& run, const LwrParameters& plant, const LwrParameters& controller) {
  run.model_files = {{plant.source_file, plant.source_sha256, plant.source_text},
                     {controller.source_file, controller.source_sha256, controller.source_text}};
  if (!plant.urdf_file.empty()) run.model_files.push_back({plant.urdf_file, plant.urdf_sha256, plant.urdf_text});
  run.parameters.emplace_back(kModelFileHashAttribute, plant.source_sha256);
  run.parameters.emplace_back(kControllerFileHashAttribute, controller.source_sha256);
  run.parameters.emplace_back(kUrdfHashAttribute, plant.urdf_sha256);
}

}  // namespace lwr
