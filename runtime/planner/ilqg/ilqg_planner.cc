#include "runtime/planner/ilqg/ilqg_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "runtime/cost/residual_sensor.h"
#include "runtime/cost/transition_condition.h"
#include "runtime/model/planning_dynamics.h"
#include "runtime/model/smooth_contact.h"
#include "runtime/planner/substep_jacobians.h"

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
  SubstepScratch substep_scratch;
  CostState cost_state;      // the cost machine inside a rollout
  std::vector<double> condition;

  Worker(const mjModel* source, int nr, int ndx, int np, int condition_dim)
      : model(CopyModel(source)),
        data(mj_makeData(model.get())),
        cost_derivatives(nr, ndx, source->nu),
        evaluator(model.get()),
        C(static_cast<size_t>(source->nsensordata) * ndx),
        D(static_cast<size_t>(source->nsensordata) * source->nu),
        dx(ndx),
        A(static_cast<size_t>(ndx) * ndx),
        B(static_cast<size_t>(ndx) * source->nu),
        substep_scratch(ndx),
        condition(std::max(1, condition_dim)) {
    cost_state.parameters.assign(np, 0.0);
  }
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
      np_(library.parameter_dim),
      residual_address_(ResidualAddress(model)),
      pool_(options.threads),
      mu_(options.mu_initial) {
  for (const CostDefinition& cost : library.costs) {
    bool any = false;
    for (const TransitionDefinition& t : cost.transitions) any = any || t.predicted;
    predicts_.push_back(options.predict_transitions && any);
  }
  std::string unused;
  KnotSteps(options.schedule, &steps_, &unused);
  for (const CostDefinition& cost : library.costs) {
    const double own = cost.max_substep, planner = options.max_substep;
    Substeps substeps;
    substeps.longest = own > 0 && planner > 0 ? std::min(own, planner) : std::max(own, planner);
    for (double h : steps_) {
      const int n = substeps.longest > 0 ? std::max(1, static_cast<int>(std::ceil(h / substeps.longest - 1e-9))) : 1;
      substeps.count.push_back(n);
      substeps.length.push_back(h / n);
    }
    substeps_by_cost_.push_back(substeps);
  }
  substeps_ = &substeps_by_cost_[0];
  const int T = options.schedule.knots;
  for (int w = 0; w < pool_.size(); w++) {
    workers_.push_back(std::make_unique<Worker>(model, nr_, ndx_, np_, library.max_condition_dim));
    BindResidual(workers_.back()->model.get(), library, ids_);
  }
  nominal_.Allocate(model, T, nr_, np_);
  candidates_.resize(options.line_search.size());
  for (Trajectory& c : candidates_) c.Allocate(model, T, nr_, np_);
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
  sources_.reserve(fd_knots_.size());
}

IlqgPlanner::~IlqgPlanner() {
  for (auto& w : workers_) UnbindResidual(w->model.get());
}

void IlqgPlanner::Reset() {
  have_policy_ = false;
  mu_ = options_.mu_initial;
  std::fill(warm_k_.begin(), warm_k_.end(), 0.0);
}

void IlqgPlanner::SetUserdata(const CostState& cost_state, mjData* d) const {
  d->userdata[kUserdataCostIndex] = cost_state.cost;
  d->userdata[kUserdataTimeInCost] = d->time - cost_state.entered_time;
  std::copy(cost_state.parameters.begin(), cost_state.parameters.end(), d->userdata + kUserdataParameters);
}

void IlqgPlanner::SaveCostState(const CostState& cost_state, const mjData* d, int i, Trajectory* tr) const {
  tr->cost_index[i] = cost_state.cost;
  tr->entered_time[i] = cost_state.entered_time;
  std::copy(cost_state.parameters.begin(), cost_state.parameters.end(), tr->parameters.begin() + i * np_);
  const int nmocap = tr->nmocap;
  if (nmocap) {
    std::memcpy(tr->mocap_pos.data() + i * 3 * nmocap, d->mocap_pos, sizeof(double) * 3 * nmocap);
    std::memcpy(tr->mocap_quat.data() + i * 4 * nmocap, d->mocap_quat, sizeof(double) * 4 * nmocap);
  }
}

template <typename ControlLaw>
void IlqgPlanner::Rollout(Worker& worker, const State& state, const CostSnapshot& snapshot, ControlLaw control,
                          Trajectory* tr) const {
  mjModel* m = worker.model.get();
  mjData* d = worker.data.get();
  const int T = tr->knots, nq = m->nq, nv = m->nv, na = m->na, nu = m->nu;
  // Only what a rollout reads is reset: mj_resetData would clear the whole arena (about 11 MB, 150 us).
  state.ToData(d);
  std::fill(d->qacc_warmstart, d->qacc_warmstart + nv, 0.0);
  std::fill(d->qfrc_applied, d->qfrc_applied + nv, 0.0);
  std::fill(d->xfrc_applied, d->xfrc_applied + 6 * m->nbody, 0.0);
  CostState& cs = worker.cost_state;
  cs.cost = snapshot.cost_index;
  cs.entered_time = snapshot.cost_entered_time;
  std::copy(snapshot.parameters.begin(), snapshot.parameters.end(), cs.parameters.begin());
  const int bad_before = d->warning[mjWARN_BADQACC].number;
  tr->total_cost = 0;
  tr->diverged = false;
  const SmoothContactReuse reuse;  // each step's implicit terms at its forward pass's state
  for (int i = 0; i < T; i++) {
    tr->time[i] = d->time;
    std::memcpy(tr->qpos.data() + i * nq, d->qpos, sizeof(double) * nq);
    std::memcpy(tr->qvel.data() + i * nv, d->qvel, sizeof(double) * nv);
    if (na) std::memcpy(tr->act.data() + i * na, d->act, sizeof(double) * na);
    std::memcpy(tr->qacc_warmstart.data() + i * nv, d->qacc_warmstart, sizeof(double) * nv);
    double* u = tr->ctrl.data() + i * nu;
    const bool terminal = i == T - 1;
    if (!terminal) {
      control(i, d, u);
      for (int j = 0; j < nu; j++) u[j] = std::min(std::max(u[j], ctrl_lower_[j]), ctrl_upper_[j]);
    } else {
      std::memcpy(u, u - nu, sizeof(double) * nu);
    }
    std::memcpy(d->ctrl, u, sizeof(double) * nu);
    SetUserdata(cs, d);
    // The knot's cost tries its transitions on this knot's state (the first knot's were tried by the agent on
    // the same state). a step is mj_checkPos, mj_checkVel, mj_forward, mj_checkAcc, then the integration: the forward
    // pass is split off so that the conditions see it, and rerun only for the residual when a cost switched.
    const bool try_transitions = i > 0 && predicts_[cs.cost];
    if (try_transitions || terminal) {
      if (!terminal) {
        mj_checkPos(m, d);
        mj_checkVel(m, d);
      }
      m->opt.timestep = terminal ? substeps_->length.back() : substeps_->length[i];
      mj_forward(m, d);
      if (!terminal) mj_checkAcc(m, d);
      if (try_transitions && FireFirstTransition(m, d, library_, ids_.data(), TransitionScope::kRollout,
                                                 snapshot.weights[cs.cost].data(), &cs, worker.condition.data())
                                         .position >= 0) {
        SetUserdata(cs, d);
        mj_sensorAcc(m, d);  // the residual is an acceleration-stage sensor
      }
    }
    SaveCostState(cs, d, i, tr);
    // The residual of the state before the step (sensors are computed before integration).
    if (!terminal) {
      m->opt.timestep = substeps_->length[i];
      if (try_transitions) {
        std::memcpy(tr->residual.data() + i * nr_, d->sensordata + residual_address_, sizeof(double) * nr_);
        IntegrateAfterForward(m, d);
      } else {
        PlanningStep(m, d);
        std::memcpy(tr->residual.data() + i * nr_, d->sensordata + residual_address_, sizeof(double) * nr_);
      }
      // The rest of the interval, the control held.
      for (int k = 1; k < substeps_->count[i]; k++) PlanningStep(m, d, StepSensors::kSkip);
      for (int j = 0; j < nv && !tr->diverged; j++) tr->diverged = !(std::fabs(d->qvel[j]) <= options_.max_speed);
    } else {
      std::memcpy(tr->residual.data() + i * nr_, d->sensordata + residual_address_, sizeof(double) * nr_);
    }
    const double scale = terminal ? options_.terminal_scale * steps_.back() : steps_[i];
    tr->cost[i] = scale * CostValue(library_.costs[cs.cost], snapshot.weights[cs.cost].data(),
                                    tr->residual.data() + i * nr_);
    tr->total_cost += tr->cost[i];
  }
  if (tr->diverged || d->warning[mjWARN_BADQACC].number != bad_before || !std::isfinite(tr->total_cost)) {
    tr->diverged = true;
    tr->total_cost = std::numeric_limits<double>::infinity();
  }
}

void IlqgPlanner::LoadKnotIntoData(const Trajectory& tr, int i, mjData* d) const {
  const int nq = tr.nq, nv = tr.nv, na = tr.na, nu = tr.nu, nmocap = tr.nmocap;
  d->time = tr.time[i];
  std::memcpy(d->qpos, tr.qpos.data() + i * nq, sizeof(double) * nq);
  std::memcpy(d->qvel, tr.qvel.data() + i * nv, sizeof(double) * nv);
  if (na) std::memcpy(d->act, tr.act.data() + i * na, sizeof(double) * na);
  std::memcpy(d->ctrl, tr.ctrl.data() + i * nu, sizeof(double) * nu);
  std::memcpy(d->qacc_warmstart, tr.qacc_warmstart.data() + i * nv, sizeof(double) * nv);
  if (nmocap) {
    std::memcpy(d->mocap_pos, tr.mocap_pos.data() + i * 3 * nmocap, sizeof(double) * 3 * nmocap);
    std::memcpy(d->mocap_quat, tr.mocap_quat.data() + i * 4 * nmocap, sizeof(double) * 4 * nmocap);
  }
  d->userdata[kUserdataCostIndex] = tr.cost_index[i];
  d->userdata[kUserdataTimeInCost] = tr.time[i] - tr.entered_time[i];
  std::copy(tr.parameters.begin() + i * np_, tr.parameters.begin() + (i + 1) * np_, d->userdata + kUserdataParameters);
}

void IlqgPlanner::FiniteDifference(Worker& worker, int i) {
  mjModel* m = worker.model.get();
  mjData* d = worker.data.get();
  const int T = nominal_.knots;
  const bool terminal = i == T - 1;
  LoadKnotIntoData(nominal_, i, d);
  m->opt.timestep = terminal ? substeps_->length.back() : substeps_->length[i];
  double* A = A_.data() + static_cast<size_t>(i) * ndx_ * ndx_;
  double* B = B_.data() + static_cast<size_t>(i) * ndx_ * nu_;
  PlanningTransitionDerivatives(m, d, options_.fd_epsilon, options_.fd_centered, terminal ? nullptr : A,
                                terminal ? nullptr : B, worker.C.data(), terminal ? nullptr : worker.D.data());
  // Keep the residual rows of the sensor Jacobians.
  std::memcpy(C_.data() + static_cast<size_t>(i) * nr_ * ndx_,
              worker.C.data() + static_cast<size_t>(residual_address_) * ndx_, sizeof(double) * nr_ * ndx_);
  if (!terminal) {
    std::memcpy(D_.data() + static_cast<size_t>(i) * nr_ * nu_,
                worker.D.data() + static_cast<size_t>(residual_address_) * nu_, sizeof(double) * nr_ * nu_);
    ComposeSubstepJacobians(substeps_->count[i], Eigen::Map<RowMajorMatrix>(A, ndx_, ndx_),
                            Eigen::Map<RowMajorMatrix>(B, ndx_, nu_), &worker.substep_scratch);
  }
}


bool IlqgPlanner::DerivativesJumped(int i) const {
  if (i == nominal_.knots - 1) return false;  // the terminal knot has no dynamics Jacobians
  const double limit = options_.fd_jump_limit;
  const double* A = A_.data() + static_cast<size_t>(i) * ndx_ * ndx_;
  const double* B = B_.data() + static_cast<size_t>(i) * ndx_ * nu_;
  for (int k = 0; k < ndx_ * ndx_; k++) {
    if (!(std::fabs(A[k]) <= limit)) return true;
  }
  for (int k = 0; k < ndx_ * nu_; k++) {
    if (!(std::fabs(B[k]) <= limit)) return true;
  }
  return false;
}

int IlqgPlanner::InterpolateSkippedKnots() {
  const int T = nominal_.knots;
  auto blend = [](std::vector<double>& v, size_t size, int a, int b, int i, double w) {
    const double* va = v.data() + a * size;
    const double* vb = v.data() + b * size;
    double* vi = v.data() + i * size;
    for (size_t k = 0; k < size; k++) vi[k] = (1 - w) * va[k] + w * vb[k];
  };
  // The knots whose finite differences can be trusted; the others are filled in from them.
  sources_.clear();
  for (int i : fd_knots_) {
    if (!DerivativesJumped(i)) sources_.push_back(i);
  }
  const int jumped = static_cast<int>(fd_knots_.size() - sources_.size());
  if (sources_.empty()) return jumped;
  // Before the first trusted knot its derivatives hold. The last is always the terminal knot, which has no
  // dynamics Jacobians to jump and is always differentiated.
  for (int i = 0; i < sources_.front(); i++) {
    blend(A_, static_cast<size_t>(ndx_) * ndx_, sources_.front(), sources_.front(), i, 0.0);
    blend(B_, static_cast<size_t>(ndx_) * nu_, sources_.front(), sources_.front(), i, 0.0);
    blend(C_, static_cast<size_t>(nr_) * ndx_, sources_.front(), sources_.front(), i, 0.0);
    blend(D_, static_cast<size_t>(nr_) * nu_, sources_.front(), sources_.front(), i, 0.0);
  }
  for (size_t k = 0; k + 1 < sources_.size(); k++) {
    const int a = sources_[k], b = sources_[k + 1];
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
  return jumped;
}

void IlqgPlanner::CostDerivativesAt(Worker& worker, int i, const CostSnapshot& snapshot) {
  const int T = nominal_.knots;
  const bool terminal = i == T - 1;
  const double* C = C_.data() + static_cast<size_t>(i) * nr_ * ndx_;
  const double* D = terminal ? nullptr : D_.data() + static_cast<size_t>(i) * nr_ * nu_;
  const double scale = terminal ? options_.terminal_scale * steps_.back() : steps_[i];
  const int c = nominal_.cost_index[i];
  worker.cost_derivatives.Compute(library_.costs[c], snapshot.weights[c].data(),
                                  nominal_.residual.data() + i * nr_, C, D, scale, lx_.data() + i * ndx_,
                                  terminal ? nullptr : lu_.data() + i * nu_,
                                  lxx_.data() + static_cast<size_t>(i) * ndx_ * ndx_,
                                  terminal ? nullptr : luu_.data() + static_cast<size_t>(i) * nu_ * nu_,
                                  terminal ? nullptr : lux_.data() + static_cast<size_t>(i) * nu_ * ndx_);
}

IterationReport IlqgPlanner::Iterate(const State& state, const CostSnapshot& snapshot) {
  CheckSnapshot(snapshot);
  const auto start = std::chrono::steady_clock::now();
  IterationReport report;
  // The whole iteration (warm start, derivatives, line search) integrates in its starting cost's substeps,
  // also past a switch it predicts inside the horizon: the policy's knots then share one set of dynamics.
  substeps_ = &substeps_by_cost_[snapshot.cost_index];
  report.max_substep = substeps_->longest;
  RolloutWarmStart(state, snapshot, &report);       // 1) rollout
  // A residual that is not finite would make the cost inf or NaN and the gains garbage: the iteration stops
  // there, naming the term, and the previous policy stays.
  report.non_finite = FindNonFiniteResidual();
  if (report.non_finite.empty()) {
    Differentiate(snapshot, &report);                // 2) derivatives
    report.non_finite = FindNonFiniteDerivative();
  }
  if (!report.non_finite.empty()) {
    report.cost_after = nominal_.total_cost;
    report.total_ms = MillisecondsSince(start);
    return report;
  }
  const bool have_gains = Sweeps(state, snapshot, &report);  // 3-4) backward pass and line search
  if (!have_gains) gains_.assign(static_cast<size_t>(nominal_.knots) * nu_ * ndx_, 0.0);
  report.cost_after = nominal_.total_cost;
  report.predicted_switch_knot = nominal_.FirstSwitchKnot();
  report.predicted_cost = nominal_.cost_index[nominal_.knots - 1];
  MakePolicy(state, snapshot);                       // 5) the new policy
  report.total_ms = MillisecondsSince(start);
  return report;
}

namespace {

// True when every value of `values` is finite: their sum is, unless finite values overflowed it (then each is
// looked at).
bool AllFinite(const double* values, size_t n) {
  double sum = 0;
  for (size_t i = 0; i < n; i++) sum += values[i];
  if (std::isfinite(sum)) return true;
  for (size_t i = 0; i < n; i++) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
}

}  // namespace

std::string IlqgPlanner::DescribeResidualRow(int knot, int row) const {
  const CostDefinition& cost = library_.costs[nominal_.cost_index[knot]];
  char where[160];
  std::snprintf(where, sizeof(where), " at knot %d (t=%.3f s)", knot, nominal_.time[knot]);
  for (const TermDefinition& t : cost.terms) {
    if (row >= t.residual_offset && row < t.residual_offset + t.dim) {
      return "cost '" + cost.name + "', term '" + t.name + "', residual component " +
             std::to_string(row - t.residual_offset) + where;
    }
  }
  return "cost '" + cost.name + "', residual row " + std::to_string(row) + " (no term of the cost)" + where;
}

std::string IlqgPlanner::FindNonFiniteResidual() const {
  const Trajectory& tr = nominal_;
  for (int i = 0; i < tr.knots; i++) {
    // A state that is not finite is the dynamics' divergence (Trajectory::diverged), not a term's.
    if (!AllFinite(tr.qpos.data() + static_cast<size_t>(i) * tr.nq, tr.nq) ||
        !AllFinite(tr.qvel.data() + static_cast<size_t>(i) * tr.nv, tr.nv)) {
      return "";
    }
    const double* r = tr.residual.data() + static_cast<size_t>(i) * nr_;
    if (AllFinite(r, nr_)) continue;
    for (int row = 0; row < nr_; row++) {
      if (!std::isfinite(r[row])) {
        return DescribeResidualRow(i, row) + " is " + (std::isnan(r[row]) ? "NaN" : r[row] > 0 ? "inf" : "-inf");
      }
    }
  }
  return "";
}

std::string IlqgPlanner::FindNonFiniteDerivative() const {
  const int T = nominal_.knots;
  for (int i = 0; i < T; i++) {
    const double* C = C_.data() + static_cast<size_t>(i) * nr_ * ndx_;
    if (!AllFinite(C, static_cast<size_t>(nr_) * ndx_)) {
      for (int row = 0; row < nr_; row++) {
        if (!AllFinite(C + static_cast<size_t>(row) * ndx_, ndx_)) {
          return "the state derivative of " + DescribeResidualRow(i, row) + " is not finite";
        }
      }
    }
    if (i < T - 1) {
      const double* D = D_.data() + static_cast<size_t>(i) * nr_ * nu_;
      if (!AllFinite(D, static_cast<size_t>(nr_) * nu_)) {
        for (int row = 0; row < nr_; row++) {
          if (!AllFinite(D + static_cast<size_t>(row) * nu_, nu_)) {
            return "the control derivative of " + DescribeResidualRow(i, row) + " is not finite";
          }
        }
      }
      if (!AllFinite(A_.data() + static_cast<size_t>(i) * ndx_ * ndx_, static_cast<size_t>(ndx_) * ndx_) ||
          !AllFinite(B_.data() + static_cast<size_t>(i) * ndx_ * nu_, static_cast<size_t>(ndx_) * nu_)) {
        char where[96];
        std::snprintf(where, sizeof(where), " at knot %d (t=%.3f s)", i, nominal_.time[i]);
        return std::string("the dynamics' derivatives are not finite") + where;
      }
    }
  }
  return "";
}

void IlqgPlanner::CheckSnapshot(const CostSnapshot& snapshot) const {
  bool weights_fit = snapshot.weights.size() == library_.costs.size();
  for (size_t c = 0; weights_fit && c < library_.costs.size(); c++) {
    weights_fit = snapshot.weights[c].size() == library_.costs[c].terms.size();
  }
  if (!weights_fit || static_cast<int>(snapshot.parameters.size()) != np_ || snapshot.cost_index < 0 ||
      snapshot.cost_index >= static_cast<int>(library_.costs.size())) {
    throw std::invalid_argument("IlqgPlanner::Iterate: the cost snapshot does not fit library '" + library_.name +
                                "' (a weight per term of every cost, " + std::to_string(np_) +
                                " parameters, a valid cost index)");
  }
}

void IlqgPlanner::RolloutWarmStart(const State& state, const CostSnapshot& snapshot, IterationReport* report) {
  // The previous policy, shifted to the new start time by evaluating it at the knot times, with its feedback
  // (or open loop), from the new state.
  const auto phase = std::chrono::steady_clock::now();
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
      report->warm_start_feedback = true;
    }
  } else {
    Rollout(*workers_[0], state, snapshot, [&](int, const mjData*, double* u) { std::fill(u, u + nu_, 0.0); },
            &nominal_);
  }
  report->cost_before = nominal_.total_cost;
  report->rollout_ms = MillisecondsSince(phase);
}

void IlqgPlanner::Differentiate(const CostSnapshot& snapshot, IterationReport* report) {
  // Finite differences at the differentiated knots in parallel, linear interpolation in time at the others,
  // then the cost derivatives of every knot.
  const auto phase = std::chrono::steady_clock::now();
  pool_.ParallelFor(static_cast<int>(fd_knots_.size()),
                    [&](int k, int worker) { FiniteDifference(*workers_[worker], fd_knots_[k]); });
  report->jumped_knots = InterpolateSkippedKnots();
  pool_.ParallelFor(nominal_.knots, [&](int knot, int worker) { CostDerivativesAt(*workers_[worker], knot, snapshot); });
  report->derivatives_ms = MillisecondsSince(phase);
}

bool IlqgPlanner::Sweeps(const State& state, const CostSnapshot& snapshot, IterationReport* report) {
  // The sweeps after the first keep the dynamics and residual Jacobians of the first (finite differences are
  // most of an iteration) and recompute only the cost derivatives at the new nominal, as long as each improves.
  const int T = nominal_.knots;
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
  lq.ctrl_lower = ctrl_lower_.data();
  lq.ctrl_upper = ctrl_upper_.data();
  BackwardPassResult backward;
  bool have_gains = false;
  for (int pass = 0; pass < std::max(1, options_.sweeps); pass++) {
    if (pass > 0) {
      if (!report->improved) break;
      const auto phase = std::chrono::steady_clock::now();
      pool_.ParallelFor(T, [&](int knot, int worker) { CostDerivativesAt(*workers_[worker], knot, snapshot); });
      report->derivatives_ms += MillisecondsSince(phase);
    }
    lq.ctrl = nominal_.ctrl.data();
    if (!RegularizedBackwardPass(lq, &backward, report)) {
      if (pass == 0) report->backward_failed = true;
      break;
    }
    gains_.swap(backward.K);  // the last successful backward pass's K, for the policy
    have_gains = true;
    if (!LineSearch(state, snapshot, backward, pass, report)) break;
  }
  return have_gains;
}

bool IlqgPlanner::RegularizedBackwardPass(const LqModel& lq, BackwardPassResult* backward, IterationReport* report) {
  const auto phase = std::chrono::steady_clock::now();
  bool success = false;
  for (int attempt = 0; attempt < options_.max_regularization_attempts; attempt++) {
    *backward = BackwardPass(lq, mu_, warm_k_);
    report->backward_attempts++;
    if (backward->success) {
      success = true;
      break;
    }
    mu_ = std::min(options_.mu_max, std::max(options_.mu_min, mu_ * options_.mu_increase));
  }
  report->mu = mu_;
  report->backward_ms += MillisecondsSince(phase);
  return success;
}

bool IlqgPlanner::LineSearch(const State& state, const CostSnapshot& snapshot, const BackwardPassResult& backward,
                             int pass, IterationReport* report) {
  // Every line-search step of a batch rolled out in parallel; the best that lowers the cost wins.
  const auto phase = std::chrono::steady_clock::now();
  report->clamped_controls = backward.clamped_controls;
  warm_k_ = backward.k;
  const int alphas = static_cast<int>(options_.line_search.size());
  const int batch = options_.line_search_batch > 0 ? std::min(options_.line_search_batch, alphas) : alphas;
  auto expected = [&](double alpha) {
    return -(alpha * backward.expected_linear + alpha * alpha * backward.expected_quadratic);
  };
  int best = -1;
  // A later sweep only refines what the first found: it tries the first batch and no smaller steps.
  const int tried = pass > 0 && batch < alphas ? batch : alphas;
  for (int first = 0; first < tried && best < 0; first += batch) {
    const int count = std::min(batch, tried - first);
    pool_.ParallelFor(count, [&](int b, int worker) {
      Worker& w = *workers_[worker];
      const double alpha = options_.line_search[first + b];
      Rollout(w, state, snapshot,
              [&](int i, const mjData* d, double* u) {
                w.evaluator.StateDifference(d->qpos, d->qvel, d->act, nominal_.qpos.data() + i * nominal_.nq,
                                            nominal_.qvel.data() + i * nominal_.nv,
                                            nominal_.act.data() + i * nominal_.na, w.dx.data());
                const double* K = gains_.data() + static_cast<size_t>(i) * nu_ * ndx_;
                for (int r = 0; r < nu_; r++) {
                  double v = nominal_.ctrl[i * nu_ + r] + alpha * backward.k[i * nu_ + r];
                  for (int c = 0; c < ndx_; c++) v += K[r * ndx_ + c] * w.dx[c];
                  u[r] = v;
                }
              },
              &candidates_[first + b]);
    });
    report->line_search_rollouts += count;
    for (int a = first; a < first + count; a++) {
      const Trajectory& c = candidates_[a];
      const double actual = nominal_.total_cost - c.total_cost;
      if (c.diverged || !(actual > 0)) continue;
      if (actual < options_.min_reduction_ratio * expected(options_.line_search[a])) continue;
      if (best < 0 || c.total_cost < candidates_[best].total_cost) best = a;
    }
  }
  report->sweeps++;
  if (best < 0) {
    // No step improved: the quadratic model was poor, or the plan has converged on a state that moves on next
    // iteration. A larger mu shortens the next steps but also weakens the policy's gains, so a failed line
    // search raises it only up to mu_line_search_max.
    mu_ = std::max(mu_, std::min(options_.mu_line_search_max, mu_ * options_.mu_increase));
    report->line_search_ms += MillisecondsSince(phase);
    return false;
  }
  const double alpha = options_.line_search[best];
  report->improved = true;
  report->alpha = alpha;
  report->expected_reduction = expected(alpha);
  report->reduction_ratio = (nominal_.total_cost - candidates_[best].total_cost) / report->expected_reduction;
  std::swap(nominal_, candidates_[best]);
  mu_ = std::max(options_.mu_min, mu_ * options_.mu_decrease);
  report->line_search_ms += MillisecondsSince(phase);
  return true;
}

void IlqgPlanner::MakePolicy(const State& state, const CostSnapshot& snapshot) {
  // The nominal trajectory with the backward pass's gains (zero if it failed).
  const int T = nominal_.knots;
  LinearFeedbackPolicy& p = policy_;
  std::copy(nominal_.time.begin(), nominal_.time.end(), p.time.begin());
  std::copy(nominal_.qpos.begin(), nominal_.qpos.end(), p.qpos.begin());
  std::copy(nominal_.qvel.begin(), nominal_.qvel.end(), p.qvel.begin());
  std::copy(nominal_.act.begin(), nominal_.act.end(), p.act.begin());
  std::copy(nominal_.ctrl.begin(), nominal_.ctrl.end(), p.ctrl.begin());
  const size_t gain = static_cast<size_t>(nu_) * ndx_;
  std::copy(gains_.begin(), gains_.begin() + (T - 1) * gain, p.feedback.begin());
  std::copy(gains_.begin() + (T - 2) * gain, gains_.begin() + (T - 1) * gain, p.feedback.begin() + (T - 1) * gain);
  if (options_.policy_feedback != 1.0) {
    for (double& k : p.feedback) k *= options_.policy_feedback;
  }
  p.Finalize(model_);
  p.plan_time = state.time;
  p.sequence = ++sequence_;
  p.cost_index = snapshot.cost_index;
  have_policy_ = true;
}

double IlqgPlanner::BareFiniteDifferenceMs() {
  Worker& w = *workers_[0];
  const int T = nominal_.knots;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < T; i++) {
    LoadKnotIntoData(nominal_, i, w.data.get());
    w.model->opt.timestep = i < T - 1 ? substeps_->length[i] : substeps_->length.back();
    PlanningTransitionDerivatives(w.model.get(), w.data.get(), options_.fd_epsilon, options_.fd_centered,
                                  w.A.data(), w.B.data(), w.C.data(), w.D.data());
  }
  return MillisecondsSince(start);
}

}  // namespace hmpc
