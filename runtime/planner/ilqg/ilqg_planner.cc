#include "runtime/planner/ilqg/ilqg_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

#include "runtime/cost/residual_sensor.h"

namespace hmpc {
namespace {

double MillisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

// Everything one thread needs to roll out and differentiate without touching another's memory: its own
// model copy (the knot step lives in opt.timestep), data, cost-derivative scratch and policy evaluator.
struct IlqgPlanner::Worker {
  UniqueModel model;
  UniqueData data;
  CostDerivatives cost_derivatives;
  PolicyEvaluator evaluator;
  std::vector<double> C, D;  // finite-difference sensor Jacobians, all sensors
  std::vector<double> dx;
  std::vector<double> A, B;  // dynamics Jacobians for BareFiniteDifferenceMs, which must not touch the LQ model

  Worker(const mjModel* source, int nr, int ndx)
      : model(CopyModel(source)),
        data(mj_makeData(model.get())),
        cost_derivatives(nr, ndx, source->nu),
        evaluator(model.get()),
        C(static_cast<size_t>(source->nsensordata) * ndx),
        D(static_cast<size_t>(source->nsensordata) * source->nu),
        dx(ndx),
        A(static_cast<size_t>(ndx) * ndx),
        B(static_cast<size_t>(ndx) * source->nu) {}
};

std::unique_ptr<IlqgPlanner> IlqgPlanner::Create(const mjModel* model, const BehaviorLibrary& library,
                                                 const IlqgOptions& options, std::string* error) {
  std::string why;
  if (!library.Validate(&why)) {
    *error = why;
    return nullptr;
  }
  if (ResidualAddress(model) < 0 || model->sensor_dim[mj_name2id(model, mjOBJ_SENSOR, kResidualSensorName)] !=
                                        library.residual_dim) {
    *error = "the planning model has no residual sensor of dimension " + std::to_string(library.residual_dim) +
             " (load it with LoadPlanningModel for this library)";
    return nullptr;
  }
  if (model->nuserdata < UserdataSize(library)) {
    *error = "the planning model's userdata is too small for the residual context";
    return nullptr;
  }
  std::vector<double> steps;
  if (!KnotSteps(options.schedule, &steps, &why)) {
    *error = why;
    return nullptr;
  }
  if (options.line_search.empty()) {
    *error = "the line search needs at least one step size";
    return nullptr;
  }
  std::vector<int> ids;
  if (!ResolveObjects(model, library, &ids, &why)) {
    *error = why;
    return nullptr;
  }
  return std::unique_ptr<IlqgPlanner>(new IlqgPlanner(model, library, options, std::move(ids)));
}

IlqgPlanner::IlqgPlanner(const mjModel* model, const BehaviorLibrary& library, const IlqgOptions& options,
                         std::vector<int> ids)
    : model_(model),
      library_(library),
      options_(options),
      ids_(std::move(ids)),
      ndx_(2 * model->nv + model->na),
      nu_(model->nu),
      nr_(library.residual_dim),
      residual_address_(ResidualAddress(model)),
      pool_(options.threads),
      mu_(options.mu_initial) {
  std::string unused;
  KnotSteps(options.schedule, &steps_, &unused);
  const int T = options.schedule.knots;
  for (int w = 0; w < pool_.size(); w++) {
    workers_.push_back(std::make_unique<Worker>(model, nr_, ndx_));
    BindResidual(workers_.back()->model.get(), library, ids_);
  }
  nominal_.Allocate(model, T, nr_);
  candidates_.resize(options.line_search.size());
  for (Trajectory& c : candidates_) c.Allocate(model, T, nr_);
  policy_.Allocate(model, T);
  warm_k_.assign(static_cast<size_t>(T) * nu_, 0.0);
  ctrl_lower_.resize(nu_);
  ctrl_upper_.resize(nu_);
  for (int j = 0; j < nu_; j++) {
    const bool limited = model->actuator_ctrllimited[j];
    ctrl_lower_[j] = limited ? model->actuator_ctrlrange[2 * j] : -std::numeric_limits<double>::infinity();
    ctrl_upper_[j] = limited ? model->actuator_ctrlrange[2 * j + 1] : std::numeric_limits<double>::infinity();
  }
  const size_t t = T;
  A_.assign(t * ndx_ * ndx_, 0.0);
  B_.assign(t * ndx_ * nu_, 0.0);
  lx_.assign(t * ndx_, 0.0);
  lu_.assign(t * nu_, 0.0);
  lxx_.assign(t * ndx_ * ndx_, 0.0);
  luu_.assign(t * nu_ * nu_, 0.0);
  lux_.assign(t * nu_ * ndx_, 0.0);
  C_.assign(t * nr_ * ndx_, 0.0);
  D_.assign(t * nr_ * nu_, 0.0);
  // Knots differentiated by finite differences: the first fd_exact_knots, then every fd_stride-th, and the last.
  for (int i = 0; i < T; i++) {
    const bool exact = i < options.fd_exact_knots || options.fd_stride <= 1 ||
                       (i - options.fd_exact_knots + 1) % options.fd_stride == 0 || i == T - 1;
    if (exact) fd_knots_.push_back(i);
  }
}

IlqgPlanner::~IlqgPlanner() {
  for (auto& w : workers_) UnbindResidual(w->model.get());
}

void IlqgPlanner::Reset() {
  have_policy_ = false;
  mu_ = options_.mu_initial;
  std::fill(warm_k_.begin(), warm_k_.end(), 0.0);
}

void IlqgPlanner::SetUserdata(const CostSnapshot& snapshot, double time, mjData* d) const {
  d->userdata[kUserdataCostIndex] = snapshot.cost_index;
  d->userdata[kUserdataTimeInCost] = time - snapshot.cost_entered_time;
  std::copy(snapshot.parameters.begin(), snapshot.parameters.end(), d->userdata + kUserdataParameters);
}

template <typename ControlLaw>
void IlqgPlanner::Rollout(Worker& worker, const State& state, const CostSnapshot& snapshot, ControlLaw control,
                          Trajectory* tr) const {
  mjModel* m = worker.model.get();
  mjData* d = worker.data.get();
  const int T = tr->knots, nq = m->nq, nv = m->nv, na = m->na, nu = m->nu;
  const CostDefinition& cost = library_.costs[snapshot.cost_index];
  // Only what a rollout reads is reset: mj_resetData would clear the whole arena (about 11 MB, 150 us).
  state.ToData(d);
  std::fill(d->qacc_warmstart, d->qacc_warmstart + nv, 0.0);
  std::fill(d->qfrc_applied, d->qfrc_applied + nv, 0.0);
  std::fill(d->xfrc_applied, d->xfrc_applied + 6 * m->nbody, 0.0);
  const int bad_before = d->warning[mjWARN_BADQACC].number;
  tr->total_cost = 0;
  tr->diverged = false;
  for (int i = 0; i < T; i++) {
    tr->time[i] = d->time;
    std::memcpy(tr->qpos.data() + i * nq, d->qpos, sizeof(double) * nq);
    std::memcpy(tr->qvel.data() + i * nv, d->qvel, sizeof(double) * nv);
    if (na) std::memcpy(tr->act.data() + i * na, d->act, sizeof(double) * na);
    std::memcpy(tr->qacc_warmstart.data() + i * nv, d->qacc_warmstart, sizeof(double) * nv);
    SetUserdata(snapshot, d->time, d);
    double* u = tr->ctrl.data() + i * nu;
    double scale;
    if (i < T - 1) {
      control(i, d, u);
      for (int j = 0; j < nu; j++) u[j] = std::min(std::max(u[j], ctrl_lower_[j]), ctrl_upper_[j]);
      std::memcpy(d->ctrl, u, sizeof(double) * nu);
      m->opt.timestep = steps_[i];
      mj_step(m, d);  // sensors (the residual) are computed at the state before the step
      scale = steps_[i];
      for (int j = 0; j < nv && !tr->diverged; j++) tr->diverged = !(std::fabs(d->qvel[j]) <= options_.max_speed);
    } else {
      std::memcpy(u, u - nu, sizeof(double) * nu);
      std::memcpy(d->ctrl, u, sizeof(double) * nu);
      mj_forward(m, d);
      scale = options_.terminal_scale * steps_.back();
    }
    std::memcpy(tr->residual.data() + i * nr_, d->sensordata + residual_address_, sizeof(double) * nr_);
    tr->cost[i] = scale * CostValue(cost, snapshot.weights.data(), tr->residual.data() + i * nr_);
    tr->total_cost += tr->cost[i];
  }
  if (tr->diverged || d->warning[mjWARN_BADQACC].number != bad_before || !std::isfinite(tr->total_cost)) {
    tr->diverged = true;
    tr->total_cost = std::numeric_limits<double>::infinity();
  }
}

void IlqgPlanner::LoadKnotIntoData(const Trajectory& tr, int i, const CostSnapshot& snapshot, mjData* d) const {
  const int nq = tr.nq, nv = tr.nv, na = tr.na, nu = tr.nu;
  d->time = tr.time[i];
  std::memcpy(d->qpos, tr.qpos.data() + i * nq, sizeof(double) * nq);
  std::memcpy(d->qvel, tr.qvel.data() + i * nv, sizeof(double) * nv);
  if (na) std::memcpy(d->act, tr.act.data() + i * na, sizeof(double) * na);
  std::memcpy(d->ctrl, tr.ctrl.data() + i * nu, sizeof(double) * nu);
  std::memcpy(d->qacc_warmstart, tr.qacc_warmstart.data() + i * nv, sizeof(double) * nv);
  SetUserdata(snapshot, tr.time[i], d);
}

void IlqgPlanner::FiniteDifference(Worker& worker, int i, const CostSnapshot& snapshot) {
  mjModel* m = worker.model.get();
  mjData* d = worker.data.get();
  const int T = nominal_.knots;
  const bool terminal = i == T - 1;
  LoadKnotIntoData(nominal_, i, snapshot, d);
  m->opt.timestep = terminal ? steps_.back() : steps_[i];
  double* A = A_.data() + static_cast<size_t>(i) * ndx_ * ndx_;
  double* B = B_.data() + static_cast<size_t>(i) * ndx_ * nu_;
  mjd_transitionFD(m, d, options_.fd_epsilon, options_.fd_centered, terminal ? nullptr : A,
                   terminal ? nullptr : B, worker.C.data(), terminal ? nullptr : worker.D.data());
  // Keep the residual rows of the sensor Jacobians.
  std::memcpy(C_.data() + static_cast<size_t>(i) * nr_ * ndx_,
              worker.C.data() + static_cast<size_t>(residual_address_) * ndx_, sizeof(double) * nr_ * ndx_);
  if (!terminal) {
    std::memcpy(D_.data() + static_cast<size_t>(i) * nr_ * nu_,
                worker.D.data() + static_cast<size_t>(residual_address_) * nu_, sizeof(double) * nr_ * nu_);
  }
}

void IlqgPlanner::InterpolateSkippedKnots() {
  const int T = nominal_.knots;
  auto blend = [](std::vector<double>& v, size_t size, int a, int b, int i, double w) {
    const double* va = v.data() + a * size;
    const double* vb = v.data() + b * size;
    double* vi = v.data() + i * size;
    for (size_t k = 0; k < size; k++) vi[k] = (1 - w) * va[k] + w * vb[k];
  };
  for (size_t k = 0; k + 1 < fd_knots_.size(); k++) {
    const int a = fd_knots_[k], b = fd_knots_[k + 1];
    // The terminal knot has no A, B, D: interpolate those towards the last knot that has them.
    const int b_dynamics = b == T - 1 ? a : b;
    for (int i = a + 1; i < b; i++) {
      const double w = (nominal_.time[i] - nominal_.time[a]) / (nominal_.time[b] - nominal_.time[a]);
      const double wd = b_dynamics == a ? 0.0 : w;
      blend(A_, static_cast<size_t>(ndx_) * ndx_, a, b_dynamics, i, wd);
      blend(B_, static_cast<size_t>(ndx_) * nu_, a, b_dynamics, i, wd);
      blend(C_, static_cast<size_t>(nr_) * ndx_, a, b, i, w);
      blend(D_, static_cast<size_t>(nr_) * nu_, a, b_dynamics, i, wd);
    }
  }
}

void IlqgPlanner::CostDerivativesAt(Worker& worker, int i, const CostSnapshot& snapshot) {
  const int T = nominal_.knots;
  const bool terminal = i == T - 1;
  const double* C = C_.data() + static_cast<size_t>(i) * nr_ * ndx_;
  const double* D = terminal ? nullptr : D_.data() + static_cast<size_t>(i) * nr_ * nu_;
  const double scale = terminal ? options_.terminal_scale * steps_.back() : steps_[i];
  worker.cost_derivatives.Compute(library_.costs[snapshot.cost_index], snapshot.weights.data(),
                                  nominal_.residual.data() + i * nr_, C, D, scale, lx_.data() + i * ndx_,
                                  terminal ? nullptr : lu_.data() + i * nu_,
                                  lxx_.data() + static_cast<size_t>(i) * ndx_ * ndx_,
                                  terminal ? nullptr : luu_.data() + static_cast<size_t>(i) * nu_ * nu_,
                                  terminal ? nullptr : lux_.data() + static_cast<size_t>(i) * nu_ * ndx_);
}

IterationReport IlqgPlanner::Iterate(const State& state, const CostSnapshot& snapshot) {
  const auto start = std::chrono::steady_clock::now();
  IterationReport report;
  const int T = nominal_.knots;

  // 1) Rollout of the warm start: the previous policy, shifted to the new start time by evaluating it at the
  //    knot times, with its feedback (or open loop), from the new state.
  auto phase = std::chrono::steady_clock::now();
  if (have_policy_) {
    // Both warm starts, in parallel: the previous controls shifted open loop, and the previous policy with its
    // feedback; the cheaper one that did not blow up becomes the nominal.
    const int ways = options_.warm_start_feedback ? 2 : 1;
    pool_.ParallelFor(ways, [&](int way, int worker) {
      Worker& w = *workers_[worker];
      Trajectory* out = way == 0 ? &nominal_ : &candidates_[0];
      if (way == 0) {
        Rollout(w, state, snapshot, [&](int, const mjData* d, double* u) { w.evaluator.ReferenceControl(policy_, d->time, u); },
                out);
      } else {
        Rollout(w, state, snapshot,
                [&](int, const mjData* d, double* u) { w.evaluator.Evaluate(policy_, d->time, d->qpos, d->qvel, d->act, u); },
                out);
      }
    });
    if (ways == 2 && !candidates_[0].diverged && candidates_[0].total_cost < nominal_.total_cost) {
      std::swap(nominal_, candidates_[0]);
      report.warm_start_feedback = true;
    }
  } else {
    Rollout(*workers_[0], state, snapshot, [&](int, const mjData*, double* u) { std::fill(u, u + nu_, 0.0); },
            &nominal_);
  }
  report.cost_before = nominal_.total_cost;
  report.rollout_ms = MillisecondsSince(phase);

  // 2) Derivatives: finite differences at the differentiated knots in parallel, linear interpolation in time
  //    at the others, then the cost derivatives of every knot.
  phase = std::chrono::steady_clock::now();
  pool_.ParallelFor(static_cast<int>(fd_knots_.size()),
                    [&](int k, int worker) { FiniteDifference(*workers_[worker], fd_knots_[k], snapshot); });
  InterpolateSkippedKnots();
  pool_.ParallelFor(T, [&](int knot, int worker) { CostDerivativesAt(*workers_[worker], knot, snapshot); });
  report.derivatives_ms = MillisecondsSince(phase);

  // 3) Backward pass, raising the regularization until Quu is positive definite.
  phase = std::chrono::steady_clock::now();
  LqModel lq;
  lq.knots = T;
  lq.ndx = ndx_;
  lq.nu = nu_;
  lq.A = A_.data();
  lq.B = B_.data();
  lq.lx = lx_.data();
  lq.lu = lu_.data();
  lq.lxx = lxx_.data();
  lq.luu = luu_.data();
  lq.lux = lux_.data();
  lq.ctrl = nominal_.ctrl.data();
  lq.ctrl_lower = ctrl_lower_.data();
  lq.ctrl_upper = ctrl_upper_.data();
  BackwardPassResult backward;
  for (int attempt = 0; attempt < options_.max_regularization_attempts; attempt++) {
    backward = BackwardPass(lq, mu_, warm_k_);
    report.backward_attempts++;
    if (backward.success) break;
    mu_ = std::min(options_.mu_max, std::max(options_.mu_min, mu_ * options_.mu_increase));
  }
  report.mu = mu_;
  report.backward_ms = MillisecondsSince(phase);

  // 4) Forward pass: every line-search step rolled out in parallel; the best that lowers the cost wins.
  phase = std::chrono::steady_clock::now();
  int best = -1;
  if (backward.success) {
    report.clamped_controls = backward.clamped_controls;
    warm_k_ = backward.k;
    const int alphas = static_cast<int>(options_.line_search.size());
    pool_.ParallelFor(alphas, [&](int a, int worker) {
      Worker& w = *workers_[worker];
      const double alpha = options_.line_search[a];
      Rollout(w, state, snapshot,
              [&](int i, const mjData* d, double* u) {
                w.evaluator.StateDifference(d->qpos, d->qvel, d->act, nominal_.qpos.data() + i * nominal_.nq,
                                            nominal_.qvel.data() + i * nominal_.nv,
                                            nominal_.act.data() + i * nominal_.na, w.dx.data());
                const double* K = backward.K.data() + static_cast<size_t>(i) * nu_ * ndx_;
                for (int r = 0; r < nu_; r++) {
                  double v = nominal_.ctrl[i * nu_ + r] + alpha * backward.k[i * nu_ + r];
                  for (int c = 0; c < ndx_; c++) v += K[r * ndx_ + c] * w.dx[c];
                  u[r] = v;
                }
              },
              &candidates_[a]);
    });
    auto expected = [&](double alpha) {
      return -(alpha * backward.expected_linear + alpha * alpha * backward.expected_quadratic);
    };
    for (int a = 0; a < alphas; a++) {
      const Trajectory& c = candidates_[a];
      const double actual = nominal_.total_cost - c.total_cost;
      if (c.diverged || !(actual > 0)) continue;
      if (actual < options_.min_reduction_ratio * expected(options_.line_search[a])) continue;
      if (best < 0 || c.total_cost < candidates_[best].total_cost) best = a;
    }
    if (best >= 0) {
      const double alpha = options_.line_search[best];
      report.improved = true;
      report.alpha = alpha;
      report.expected_reduction = expected(alpha);
      report.reduction_ratio = (nominal_.total_cost - candidates_[best].total_cost) / report.expected_reduction;
      std::swap(nominal_, candidates_[best]);
      mu_ = std::max(options_.mu_min, mu_ * options_.mu_decrease);
    } else {
      mu_ = std::min(options_.mu_max, std::max(options_.mu_min, mu_ * options_.mu_increase));
    }
  } else {
    report.backward_failed = true;
    std::fill(backward.K.begin(), backward.K.end(), 0.0);
    backward.K.resize(static_cast<size_t>(T) * nu_ * ndx_, 0.0);
  }
  report.line_search_ms = MillisecondsSince(phase);
  report.cost_after = nominal_.total_cost;

  // 5) The new policy: the nominal trajectory with the backward pass's gains (zero if it failed).
  LinearFeedbackPolicy& p = policy_;
  std::copy(nominal_.time.begin(), nominal_.time.end(), p.time.begin());
  std::copy(nominal_.qpos.begin(), nominal_.qpos.end(), p.qpos.begin());
  std::copy(nominal_.qvel.begin(), nominal_.qvel.end(), p.qvel.begin());
  std::copy(nominal_.act.begin(), nominal_.act.end(), p.act.begin());
  std::copy(nominal_.ctrl.begin(), nominal_.ctrl.end(), p.ctrl.begin());
  const size_t gain = static_cast<size_t>(nu_) * ndx_;
  std::copy(backward.K.begin(), backward.K.begin() + (T - 1) * gain, p.feedback.begin());
  std::copy(backward.K.begin() + (T - 2) * gain, backward.K.begin() + (T - 1) * gain,
            p.feedback.begin() + (T - 1) * gain);
  if (options_.policy_feedback != 1.0) {
    for (double& k : p.feedback) k *= options_.policy_feedback;
  }
  p.Finalize(model_);
  p.plan_time = state.time;
  p.sequence = ++sequence_;
  p.cost_index = snapshot.cost_index;
  have_policy_ = true;
  report.total_ms = MillisecondsSince(start);
  return report;
}

double IlqgPlanner::BareFiniteDifferenceMs() {
  Worker& w = *workers_[0];
  const int T = nominal_.knots;
  CostSnapshot snapshot;
  snapshot.parameters = library_.DefaultParameters();
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < T; i++) {
    LoadKnotIntoData(nominal_, i, snapshot, w.data.get());
    w.model->opt.timestep = i < T - 1 ? steps_[i] : steps_.back();
    mjd_transitionFD(w.model.get(), w.data.get(), options_.fd_epsilon, options_.fd_centered, w.A.data(),
                     w.B.data(), w.C.data(), w.D.data());
  }
  return MillisecondsSince(start);
}

}  // namespace hmpc
