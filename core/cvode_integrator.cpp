#include "core/cvode_integrator.h"

#include <cstdlib>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace talus::core {

namespace {

// one checked wrapper: a negative flag becomes a SolverError naming the call and CVODE's message
void check(int flag, const char* call) {
  if (flag < 0) {
    // SUNDIALS allocates the name with malloc; the caller frees it
    char* name = CVodeGetReturnFlagName(flag);
    const std::string what = std::string(call) + " failed: " + (name ? name : "unknown flag");
    std::free(name);
    throw SolverError(what);
  }
}
template <class T>
T* check_ptr(T* p, const char* call) {
  if (p == nullptr) throw SolverError(std::string(call) + " failed: returned NULL");
  return p;
}

int rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* self = static_cast<CvodeIntegrator*>(user);
  if (self->stop_requested()) return -1;  // unrecoverable: CVode returns CV_RHSFUNC_FAIL at once
  return self->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
}

}  // namespace

struct CvodeIntegrator::Impl {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* mem = nullptr;
  ~Impl() {
    if (mem) CVodeFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

CvodeIntegrator::CvodeIntegrator(System& system, const SolverSettings& st)
    : impl_(std::make_unique<Impl>()), sys_(system), n_(system.nq() + system.nv() + system.nw()) {
  Impl& m = *impl_;
  check(SUNContext_Create(nullptr, &m.ctx), "SUNContext_Create");
  m.y = check_ptr(N_VNew_Serial(n_, m.ctx), "N_VNew_Serial");
  Eigen::VectorXd q, v;
  sys_.initial_coordinates(q, v);
  double* y = N_VGetArrayPointer(m.y);
  for (int i = 0; i < sys_.nq(); ++i) y[i] = q(i);
  for (int i = 0; i < sys_.nv(); ++i) y[sys_.nq() + i] = v(i);
  for (int i = sys_.nq() + sys_.nv(); i < n_; ++i) y[i] = 0.0;
  m.mem = check_ptr(CVodeCreate(CV_BDF, m.ctx), "CVodeCreate");
  check(CVodeInit(m.mem, rhs_callback, 0.0, m.y), "CVodeInit");
  check(CVodeSetUserData(m.mem, this), "CVodeSetUserData");
  check(CVodeSStolerances(m.mem, st.rtol, st.atol), "CVodeSStolerances");
  check(CVodeSetMaxOrd(m.mem, st.max_order), "CVodeSetMaxOrd");
  check(CVodeSetMaxNumSteps(m.mem, st.max_steps), "CVodeSetMaxNumSteps");
  if (st.max_step > 0.0) check(CVodeSetMaxStep(m.mem, st.max_step), "CVodeSetMaxStep");
  if (st.initial_step > 0.0) check(CVodeSetInitStep(m.mem, st.initial_step), "CVodeSetInitStep");
  m.A = check_ptr(SUNDenseMatrix(n_, n_, m.ctx), "SUNDenseMatrix");
  m.LS = check_ptr(SUNLinSol_Dense(m.y, m.A, m.ctx), "SUNLinSol_Dense");
  check(CVodeSetLinearSolver(m.mem, m.LS, m.A), "CVodeSetLinearSolver");
}

CvodeIntegrator::~CvodeIntegrator() = default;

int CvodeIntegrator::rhs(double t, const double* y, double* ydot) {
  const int nq = sys_.nq(), nv = sys_.nv();
  make_state(sys_.nb(), y, y + nq, t, state_);
  if (sys_.accelerations(state_, vdot_, lambda_) != SolveStatus::kOk) {
    ++bad_states_;
    return 1;  // recoverable: CVODE retries with a smaller step
  }
  sys_.coordinate_rates(y, y + nq, ydot);
  for (int i = 0; i < nv; ++i) ydot[nq + i] = vdot_(i);
  sys_.dissipated_powers(state_, ydot + nq + nv);
  return 0;
}

void CvodeIntegrator::advance_to(double t_out) {
  if (t_out <= t_) return;
  sunrealtype t_reached = t_;
  check(CVode(impl_->mem, t_out, impl_->y, &t_reached, CV_NORMAL), "CVode");
  t_ = t_reached;
}

const double* CvodeIntegrator::y() const { return N_VGetArrayPointer(impl_->y); }

SolverCounters CvodeIntegrator::counters() const {
  SolverCounters c;
  void* mem = impl_->mem;
  check(CVodeGetNumRhsEvals(mem, &c.nfe), "CVodeGetNumRhsEvals");
  check(CVodeGetNumLinRhsEvals(mem, &c.nfe_ls), "CVodeGetNumLinRhsEvals");
  check(CVodeGetNumSteps(mem, &c.nsteps), "CVodeGetNumSteps");
  check(CVodeGetNumJacEvals(mem, &c.nje), "CVodeGetNumJacEvals");
  check(CVodeGetNumErrTestFails(mem, &c.netf), "CVodeGetNumErrTestFails");
  check(CVodeGetNumNonlinSolvIters(mem, &c.nni), "CVodeGetNumNonlinSolvIters");
  check(CVodeGetNumNonlinSolvConvFails(mem, &c.nncf), "CVodeGetNumNonlinSolvConvFails");
  check(CVodeGetLastStep(mem, &c.last_step), "CVodeGetLastStep");
  c.bad_states = bad_states_;
  return c;
}

}  // namespace talus::core
