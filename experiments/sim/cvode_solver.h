#pragma once
// SUNDIALS CVODE (6.x) behind a small interface that knows nothing of Simbody:
// y' = f(t, y) with n states and m root functions g(t, y), integrated interval
// by interval. The simulator re-initialises it at every controller tick,
// because the held torque jumps there (docs/design.md sec. 9.7), and stops at the
// tick exactly (CVodeSetStopTime).
//
// Methods: BDF with Newton iteration and a dense direct linear solver
// (difference-quotient Jacobian), for stiff contact; Adams-Moulton with
// fixed-point iteration, for non-stiff motion. Tolerances: scalar relative
// and absolute.
//
// Linking (docs/design.md sec. 9.2): Simbody's libSimTKmath exports about 100
// symbols of its bundled SUNDIALS 2.3 (N_VNew_Serial, DenseGETRF, ...). This
// file is the only one that includes SUNDIALS headers; it is linked with
// SUNDIALS' static libraries and --exclude-libs,ALL (experiments/CMakeLists.txt),
// so both versions live in one binary. test_cvode_integrator runs Simbody's
// CPodes and this solver in the same process to guard that.
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace lwr {

// BDF + Newton + dense, or Adams + fixed point (experiments/sim/integrator_choice.h
// turns the integrator option into one).
enum class CvodeMethod { Bdf, Adams };


struct CvodeOptions {
  CvodeMethod method = CvodeMethod::Bdf;
  double rel_tol = 1e-5;
  double abs_tol = 1e-5;
  double max_step = 0.0;  // 0: unbounded (the stop time bounds each interval anyway)
  long max_steps = 100000;  // internal steps per call (CVODE's mxstep): CV_TOO_MUCH_WORK beyond
  // BDF: keep the difference-quotient Jacobian across re-initialisations
  // (CVODE would rebuild it, n right-hand sides, after every restart). It is
  // rebuilt when the caller invalidates it, on any second request within
  // one interval (Newton struggled) and after `jacobian_max_age` restarts.
  bool reuse_jacobian = true;
  int jacobian_max_age = 50;
};

struct CvodeCounters {
  long steps = 0;                 // internal steps
  long rhs_evaluations = 0;       // f calls, including those of the difference-quotient Jacobian
  long jacobian_evaluations = 0;
  long root_evaluations = 0;      // g calls
  long error_test_failures = 0;
  long nonlinear_failures = 0;
};

class CvodeSolver {
 public:
  // f(t, y, ydot) and g(t, y, gout) return 0 on success, > 0 for a
  // recoverable failure (CVODE retries with a smaller step), < 0 to stop.
  using Rhs = std::function<int(double t, const double* y, double* ydot)>;
  using Roots = std::function<int(double t, const double* y, double* g)>;

  CvodeSolver(int n, int num_roots, const CvodeOptions& options, Rhs rhs, Roots roots);
  ~CvodeSolver();
  CvodeSolver(const CvodeSolver&) = delete;
  CvodeSolver& operator=(const CvodeSolver&) = delete;

  // Restart the method at (t, y): order 1, a fresh Jacobian. `initial_step`
  // > 0 replaces CVODE's own estimate (e.g. the last step of the previous
  // interval).
  void reinitialize(double t, const double* y, double initial_step = 0.0);

  struct Result {
    double t = 0.0;                // where the solver stopped: t_stop or a root
    bool root = false;             // stopped at a root; see roots_found
    std::vector<int> roots_found;  // per root: 0, +1 (g rising) or -1 (g falling)
    bool reached_stop = false;     // step(): t == t_stop
  };
  // Integrates towards t_stop and returns at t_stop or at the first root
  // before it; y (n values) holds the state there. Throws std::runtime_error
  // with CVODE's flag name when the solver fails.
  Result advance(double t_stop, double* y);

  // One internal step towards t_stop (CV_ONE_STEP): returns at the end of
  // the step, at t_stop or at a root inside the step (then y is the
  // interpolated state there and the next call finishes the step). The steps
  // are those advance() takes.
  Result step(double t_stop, double* y);

  // The Jacobian cached for reuse_jacobian is stale (e.g. a contact began).
  void invalidateJacobian();

  double lastStep() const;  // the last step taken (often cut short by the stop time)
  double currentTime() const;  // where the integration stands (also after a failed call)
  double nextStep() const;  // the step CVODE would try next
  // Totals over every interval since construction (CVODE's own counters are
  // reset by each re-initialisation; these are not).
  CvodeCounters counters() const;

 private:
  Result integrate(double t_stop, double* y, int task);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lwr
