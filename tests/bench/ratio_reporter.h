#pragma once
// A console reporter that also keeps each benchmark's time (ns per call) so a
// benchmark program can print ratios between benchmarks of the same run.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>

namespace lwr::bench {

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const std::string name = r.run_name.function_name;
      // Prefer the median aggregate when repetitions are requested.
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      if (r.run_type == Run::RT_Iteration && median_.count(name)) continue;
      ns_[name] = r.GetAdjustedRealTime() * multiplier(r.time_unit);
      if (r.run_type == Run::RT_Aggregate) median_[name] = true;
    }
    ConsoleReporter::ReportRuns(runs);
  }

  bool has(const std::string& name) const { return ns_.count(name) > 0; }
  double ns(const std::string& name) const { return ns_.at(name); }

  // Prints "label: a / b = ratio (target)" when both were run.
  void ratio(const std::string& a, const std::string& b, const std::string& target = "") const {
    if (!has(a) || !has(b)) return;
    std::printf("  %-34s / %-28s = %8.2f  %s\n", a.c_str(), b.c_str(), ns(a) / ns(b), target.c_str());
  }

 private:
  static double multiplier(benchmark::TimeUnit u) {
    switch (u) {
      case benchmark::kNanosecond: return 1.0;
      case benchmark::kMicrosecond: return 1e3;
      case benchmark::kMillisecond: return 1e6;
      case benchmark::kSecond: return 1e9;
    }
    return 1.0;
  }
  std::map<std::string, double> ns_;
  std::map<std::string, bool> median_;
};

}  // namespace lwr::bench
