#pragma once
// How a run ended: ok, or failed with a reason (the run stopped early: state
// not finite, runaway joint speed, integrator failure, an exception). The
// file stores it as text, the `status` attribute and /summary field:
// "ok" or "failed: <reason>" (docs/schema.md).
#include <string>
#include <utility>

namespace lwr {

class RunStatus {
 public:
  RunStatus() = default;  // ok

  static RunStatus failure(std::string reason) {
    RunStatus s;
    s.ok_ = false;
    s.reason_ = std::move(reason);
    return s;
  }
  // The stored text back: "ok" is ok, "failed: R" fails with reason R; any
  // other text (not written by this program) fails with the text as reason.
  static RunStatus parse(const std::string& text) {
    static const std::string prefix = "failed: ";
    if (text == "ok") return RunStatus();
    if (text.compare(0, prefix.size(), prefix) == 0) return failure(text.substr(prefix.size()));
    return failure(text);
  }

  bool ok() const { return ok_; }
  const std::string& reason() const { return reason_; }  // empty when ok
  std::string text() const { return ok_ ? "ok" : "failed: " + reason_; }

  friend bool operator==(const RunStatus& a, const RunStatus& b) { return a.ok_ == b.ok_ && a.reason_ == b.reason_; }
  friend bool operator!=(const RunStatus& a, const RunStatus& b) { return !(a == b); }

 private:
  bool ok_ = true;
  std::string reason_;
};

}  // namespace lwr
