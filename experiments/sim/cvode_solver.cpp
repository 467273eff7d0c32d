#include "experiments/sim/cvode_solver.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <stdexcept>

namespace lwr {

struct CvodeSolver::Impl {
  int n = 0, m = 0;
  CvodeOptions options;
  Rhs rhs;
  Roots roots;
  SUNContext ctx = nullptr;
  void* mem = nullptr;
  N_Vector y = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  SUNNonlinearSolver NLS = nullptr;
  // reuse_jacobian: the last Jacobian built, its age in restarts, and whether
  // it was already handed out in the current interval.
  std::vector<double> jac_cache;
  bool jac_valid = false, jac_used_this_interval = false;
  int jac_age = 0;
  long jac_builds = 0;
  std::vector<double> jac_y, jac_f;
  CvodeCounters done;  // totals of the intervals before the last re-initialisation
  long rhs_calls = 0;  // counted here: CVODE's count misses the Jacobian's quotients

  static int f(realtype t, N_Vector y, N_Vector ydot, void* user) {
    Impl* self = static_cast<Impl*>(user);
    ++self->rhs_calls;
    return self->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  }
  // Forward-difference Jacobian, column j from f(y + h_j e_j), h_j =
  // sqrt(eps)·max(|y_j|, 1) (states are O(1) rad and rad/s); or the cached one.
  static int jac(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user, N_Vector, N_Vector, N_Vector) {
    Impl* self = static_cast<Impl*>(user);
    const int n = self->n;
    const bool reuse = self->options.reuse_jacobian && self->jac_valid && !self->jac_used_this_interval &&
                       self->jac_age < self->options.jacobian_max_age;
    self->jac_used_this_interval = true;
    if (!reuse) {
      const double* yv = N_VGetArrayPointer(y);
      const double* f0 = N_VGetArrayPointer(fy);
      self->jac_y.assign(yv, yv + n);
      self->jac_f.resize(static_cast<std::size_t>(n));
      self->jac_cache.resize(static_cast<std::size_t>(n) * n);
      const double srur = std::sqrt(2.220446049250313e-16);
      for (int j = 0; j < n; ++j) {
        const double h = srur * std::max(std::abs(yv[j]), 1.0);
        self->jac_y[j] = yv[j] + h;
        ++self->rhs_calls;
        const int flag = self->rhs(t, self->jac_y.data(), self->jac_f.data());
        if (flag != 0) return flag;
        self->jac_y[j] = yv[j];
        for (int i = 0; i < n; ++i) self->jac_cache[static_cast<std::size_t>(j) * n + i] = (self->jac_f[i] - f0[i]) / h;
      }
      self->jac_valid = true;
      self->jac_age = 0;
      ++self->jac_builds;
    }
    for (int j = 0; j < n; ++j) std::copy_n(&self->jac_cache[static_cast<std::size_t>(j) * n], n, SM_COLUMN_D(J, j));
    return 0;
  }

  static int g(realtype t, N_Vector y, realtype* gout, void* user) {
    return static_cast<Impl*>(user)->roots(t, N_VGetArrayPointer(y), gout);
  }

  std::string last_message;  // CVODE's own text of its last error (not printed)
  static void onError(int, const char*, const char*, char* msg, void* user) {
    static_cast<Impl*>(user)->last_message = msg;
  }

  void check(int flag, const char* call) const {
    if (flag >= 0) return;
    // CVodeGetReturnFlagName returns a malloc'ed copy that is the caller's to free.
    const std::unique_ptr<char, decltype(&std::free)> name(CVodeGetReturnFlagName(flag), &std::free);
    throw std::runtime_error(std::string("CVODE ") + call + ": " + (name ? name.get() : "unknown flag") +
                             (last_message.empty() ? "" : " (" + last_message + ")"));
  }
  void checkPointer(const void* p, const char* what) const {
    if (p == nullptr) throw std::runtime_error(std::string("CVODE: ") + what + " returned NULL (SUNDIALS symbol clash?)");
  }

  // CVODE's counters since the last (re-)initialisation.
  CvodeCounters current() const {
    CvodeCounters c;
    long v = 0;
    CVodeGetNumSteps(mem, &v);
    c.steps = v;
    if (options.method == CvodeMethod::Bdf) {
      CVodeGetNumJacEvals(mem, &v);
      c.jacobian_evaluations = v;
    }
    CVodeGetNumGEvals(mem, &v);
    c.root_evaluations = v;
    CVodeGetNumErrTestFails(mem, &v);
    c.error_test_failures = v;
    CVodeGetNumNonlinSolvConvFails(mem, &v);
    c.nonlinear_failures = v;
    return c;
  }
  void bank() {
    const CvodeCounters c = current();
    done.steps += c.steps;
    done.jacobian_evaluations += c.jacobian_evaluations;
    done.root_evaluations += c.root_evaluations;
    done.error_test_failures += c.error_test_failures;
    done.nonlinear_failures += c.nonlinear_failures;
  }
};

CvodeSolver::CvodeSolver(int n, int num_roots, const CvodeOptions& options, Rhs rhs, Roots roots)
    : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.n = n;
  d.m = num_roots;
  d.options = options;
  d.rhs = std::move(rhs);
  d.roots = std::move(roots);
  d.check(SUNContext_Create(nullptr, &d.ctx), "SUNContext_Create");
  d.y = N_VNew_Serial(n, d.ctx);
  d.checkPointer(d.y, "N_VNew_Serial");
  N_VConst(0.0, d.y);
  d.mem = CVodeCreate(options.method == CvodeMethod::Bdf ? CV_BDF : CV_ADAMS, d.ctx);
  d.checkPointer(d.mem, "CVodeCreate");
  d.check(CVodeInit(d.mem, &Impl::f, 0.0, d.y), "CVodeInit");
  d.check(CVodeSetUserData(d.mem, &d), "CVodeSetUserData");
  d.check(CVodeSetErrHandlerFn(d.mem, &Impl::onError, &d), "CVodeSetErrHandlerFn");
  d.check(CVodeSStolerances(d.mem, options.rel_tol, options.abs_tol), "CVodeSStolerances");
  if (options.max_step > 0.0) d.check(CVodeSetMaxStep(d.mem, options.max_step), "CVodeSetMaxStep");
  d.check(CVodeSetMaxNumSteps(d.mem, options.max_steps), "CVodeSetMaxNumSteps");
  if (options.method == CvodeMethod::Bdf) {
    // Stiff: Newton iteration (CVODE's default nonlinear solver) with a dense
    // direct solve and a difference-quotient Jacobian.
    d.A = SUNDenseMatrix(n, n, d.ctx);
    d.checkPointer(d.A, "SUNDenseMatrix");
    d.LS = SUNLinSol_Dense(d.y, d.A, d.ctx);
    d.checkPointer(d.LS, "SUNLinSol_Dense");
    d.check(CVodeSetLinearSolver(d.mem, d.LS, d.A), "CVodeSetLinearSolver");
    d.check(CVodeSetJacFn(d.mem, &Impl::jac), "CVodeSetJacFn");
  } else {
    // Non-stiff: fixed-point (functional) iteration, no Jacobian.
    d.NLS = SUNNonlinSol_FixedPoint(d.y, 0, d.ctx);
    d.checkPointer(d.NLS, "SUNNonlinSol_FixedPoint");
    d.check(CVodeSetNonlinearSolver(d.mem, d.NLS), "CVodeSetNonlinearSolver");
  }
  if (num_roots > 0) d.check(CVodeRootInit(d.mem, num_roots, &Impl::g), "CVodeRootInit");
}

CvodeSolver::~CvodeSolver() {
  Impl& d = *impl_;
  if (d.mem) CVodeFree(&d.mem);
  if (d.NLS) SUNNonlinSolFree(d.NLS);
  if (d.LS) SUNLinSolFree(d.LS);
  if (d.A) SUNMatDestroy(d.A);
  if (d.y) N_VDestroy(d.y);
  if (d.ctx) SUNContext_Free(&d.ctx);
}

void CvodeSolver::reinitialize(double t, const double* y, double initial_step) {
  Impl& d = *impl_;
  d.bank();
  std::copy(y, y + d.n, N_VGetArrayPointer(d.y));
  d.check(CVodeReInit(d.mem, t, d.y), "CVodeReInit");
  d.jac_used_this_interval = false;
  ++d.jac_age;
  d.check(CVodeSetInitStep(d.mem, initial_step > 0.0 ? initial_step : 0.0), "CVodeSetInitStep");
}

CvodeSolver::Result CvodeSolver::advance(double t_stop, double* y) { return integrate(t_stop, y, CV_NORMAL); }

CvodeSolver::Result CvodeSolver::step(double t_stop, double* y) { return integrate(t_stop, y, CV_ONE_STEP); }

// CVode() towards t_stop in `task` mode (CV_NORMAL: up to t_stop or a root;
// CV_ONE_STEP: one internal step), never past t_stop.
CvodeSolver::Result CvodeSolver::integrate(double t_stop, double* y, int task) {
  Impl& d = *impl_;
  d.check(CVodeSetStopTime(d.mem, t_stop), "CVodeSetStopTime");
  Result r;
  realtype t_reached = 0.0;
  const int flag = CVode(d.mem, t_stop, d.y, &t_reached, task);
  d.check(flag, "CVode");
  r.t = t_reached;
  r.reached_stop = flag == CV_TSTOP_RETURN || t_reached >= t_stop;
  std::copy(N_VGetArrayPointer(d.y), N_VGetArrayPointer(d.y) + d.n, y);
  if (flag == CV_ROOT_RETURN) {
    r.root = true;
    r.roots_found.assign(static_cast<std::size_t>(d.m), 0);
    d.check(CVodeGetRootInfo(d.mem, r.roots_found.data()), "CVodeGetRootInfo");
  }
  return r;
}

void CvodeSolver::invalidateJacobian() { impl_->jac_valid = false; }

double CvodeSolver::lastStep() const {
  realtype h = 0.0;
  CVodeGetLastStep(impl_->mem, &h);
  return h;
}

double CvodeSolver::currentTime() const {
  realtype t = 0.0;
  CVodeGetCurrentTime(impl_->mem, &t);
  return t;
}

double CvodeSolver::nextStep() const {
  realtype h = 0.0;
  CVodeGetCurrentStep(impl_->mem, &h);
  return h;
}

CvodeCounters CvodeSolver::counters() const {
  const Impl& d = *impl_;
  CvodeCounters c = d.current();
  c.steps += d.done.steps;
  c.jacobian_evaluations += d.done.jacobian_evaluations;
  c.root_evaluations += d.done.root_evaluations;
  c.error_test_failures += d.done.error_test_failures;
  c.nonlinear_failures += d.done.nonlinear_failures;
  c.rhs_evaluations = d.rhs_calls;
  c.jacobian_evaluations = d.jac_builds;  // built, not handed out from the cache
  return c;
}

}  // namespace lwr
