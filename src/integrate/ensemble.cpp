// The ensemble driver: blocks of lanes, each lane one trajectory run as Loop::controlled runs it
// (integrate.cpp).
//
// A block holds W lanes of one shape (model/lane_dynamics.hpp's LaneShape) and one method. A
// round is one trial step of every lane at once: each busy lane at its own (t, h), h cut to land
// on its next stop; then per lane, in the scalar loop's order, the controller's verdict
// (rk::control) on its error norm, and on acceptance the state check, the step count and the
// observations of the stops it reached; a rejected lane only takes its smaller step size, and
// tries again in the next round with the others. A member that ends frees its lane, which takes
// the next member of its shape: its own continuation (EnsembleMember::then), which goes first in
// its block's queue, else from the block's queue, or the source; a lane with none left
// shadows a busy lane's state and model, frozen, so that its arithmetic stays that of a real
// state and never asks for a fresh first stage, and its results are ignored.
//
// Workers (ensemble_workers): a worker of width W runs one member per lane, so with few members
// the lanes are filled first and the rest goes to narrower workers: jobs / W workers of width W,
// and the remainder to one worker of the smallest width that holds it (9 members on 4 lanes:
// 4, 4, 1); while there are fewer workers than cores, the widest is split in two (4 members on
// 2 cores: 2, 2), since one member alone is fastest on a core of its own; no more members than
// cores run one per core. With many members (more than 4 workers a core) W-wide workers refill
// their lanes, as many as balanced_workers gives for the blocks. The bytes do not depend on any
// of it. plan_ensemble takes these workers except between the two: more members than the cores'
// lanes, up to 4 times as many, get a worker of W lanes a core, and turns.
//
// Turns: a member that outnumbers the lanes would otherwise wait for a whole run (the ninth of
// nine values on two workers of 4 lanes doubles the time), so the workers share a queue of
// waiting members. A lane whose member has used a slice of its time span (1/32 of it,
// checked after accepted steps) hands it over when a member waits there or the source has one
// more: the member keeps everything Loop::controlled would carry to its next step (state, time,
// step size, controller, checks and counts, the stepper's first stage), and resumes in the next
// lane free on any worker as if it had never stopped. A leg that continues (then) is handed over
// at its end instead. A worker gives the queue a member only while it runs, takes from it only
// members its free lanes can run, and leaves only when the queue is empty and its own lanes and
// queues are (a worker without busy lanes can run any member), so no member is left behind. A
// member's RunStats::seconds counts its waits too.
#include "integrate/ensemble.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

#include "integrate/lane_stepper.hpp"
#include "integrate/poincare.hpp"
#include "integrate/run_checks.hpp"
#include "model/lane_dynamics.hpp"

namespace cardan {

detail::LaneStepper::~LaneStepper() = default;

namespace {
using Clock = std::chrono::steady_clock;
}

// What a lane holds of a member's run between two of its turns.
struct detail::PausedRun {
  std::optional<RunChecks> checks;
  rk::ControllerState controller;
  double t = 0, dt = 0, target = 0, slice = 0, slice_end = 0;
  std::int64_t next = 0, evaluations = 0;
  Clock::time_point start;
  std::vector<double> x;
  FirstStage first;
};

namespace {

// The slices of a member's time span after which it may hand its lane over.
constexpr int kSlicesPerRun = 32;

// Members waiting for a turn in a lane, shared by the workers of one plan.
class Turns {
 public:
  std::size_t waiting() {
    std::lock_guard lock(mutex_);
    return queue_.size();
  }
  // The first waiting member `fits` accepts, into m.
  template <class Fits>
  bool take(EnsembleMember& m, const Fits& fits) {
    std::lock_guard lock(mutex_);
    for (auto it = queue_.begin(); it != queue_.end(); ++it) {
      if (!fits(*it)) continue;
      m = std::move(*it);
      queue_.erase(it);
      return true;
    }
    return false;
  }
  void give(EnsembleMember&& m) {
    std::lock_guard lock(mutex_);
    queue_.push_back(std::move(m));
  }

 private:
  std::mutex mutex_;
  std::deque<EnsembleMember> queue_;
};

// The step controller and the order of its error estimate: those of the method's scalar stepper.
struct LaneMethod {
  rk::StepControl control;
  int embedded_order;
};
template <class Tableau>
LaneMethod lane_method_of() {
  return {rk::default_control<Tableau>(), Tableau::embedded_order};
}
LaneMethod lane_method(Method m) {
  switch (m) {
    case Method::verner65: return lane_method_of<rk::Vern6Tableau>();
    case Method::verner87: return lane_method_of<rk::Vern8Tableau>();
    case Method::verner98: return lane_method_of<rk::Vern9Tableau>();
    case Method::dop853: return lane_method_of<rk::Dop853Tableau>();
    default: throw std::logic_error("ensemble: the method does not run in lanes");
  }
}

detail::LaneStepper* new_stepper(int width, Method method, LaneDynamics& dynamics, int n, const IntegratorSpec& spec) {
#if defined(CARDAN_HAVE_AVX2_LANES)
  if (width == 4) return detail::new_lane_stepper_avx2(method, dynamics, n, spec.atol, spec.rtol);
#endif
  if (width != 2) throw std::logic_error("ensemble: no lane stepper of this width");
  return detail::new_lane_stepper_sse2(method, dynamics, n, spec.atol, spec.rtol);
}

// The entries of a member's state: x, or the variational system's s.
std::size_t state_size_of(const EnsembleMember& m) {
  return m.tangents.vectors > 0 ? tangent_state_size(*m.model, m.tangents.vectors) : static_cast<std::size_t>(m.model->state_size());
}

// What integrate_at checks of its arguments before it runs, with its messages.
void check_arguments(const IntegratorSpec& spec, const EnsembleMember& m) {
  if (m.x0.size() != state_size_of(m))
    throw std::invalid_argument(m.tangents.vectors > 0 ? "integrate_extended_at: the state has the wrong size"
                                                       : "integrate_at: the state has the wrong size");
  if (!(spec.rtol > 0) || !(spec.atol > 0)) throw std::invalid_argument("integrator: rtol and atol must be > 0");
  if (!(spec.dt > 0)) throw std::invalid_argument("integrator.dt: must be > 0");
}

// The integrator a member starts with: its own first trial step, if it has one.
IntegratorSpec member_spec(const IntegratorSpec& spec, const EnsembleMember& m) {
  IntegratorSpec s = spec;
  if (m.dt > 0) s.dt = m.dt;
  return s;
}

// One member through integrate_at (integrate_extended_at), and the members it continues with.
void run_alone(const IntegratorSpec& spec, EnsembleMember& first) {
  for (EnsembleMember m = std::move(first);;) {
    RunStats stats;
    try {
      const IntegratorSpec s = member_spec(spec, m);
      if (m.tangents.vectors > 0) {
        const TangentSystem system(*m.model, m.tangents);
        stats = integrate_extended_at(system, s, m.x0, m.t0, m.count, m.time, m.observe);
      } else {
        stats = integrate_at(*m.model, s, m.x0, m.t0, m.count, m.time, m.observe);
      }
    } catch (...) {
      m.finish(RunStats{}, std::current_exception());
      return;
    }
    m.finish(stats, nullptr);
    EnsembleMember next;
    if (!m.then || !m.then(next)) return;
    m = std::move(next);
  }
}

// The tangent vectors a member has in lanes: 0 or 1 (with its quadratures), for up to three
// links (the lane stepper's state holds 32 entries); -1 when it must run alone.
int lane_tangents(const EnsembleMember& m) {
  if (m.tangents.vectors == 0) return 0;
  if (m.tangents.vectors == 1 && tangent_state_size(*m.model, 1) <= rk::kMaxLaneState) return 1;
  return -1;
}

// One trajectory in a lane: Loop::controlled's variables.
struct Lane {
  bool busy = false;
  EnsembleMember member;
  std::optional<detail::RunChecks> checks;
  rk::ControllerState controller;
  double t = 0, dt = 0, target = 0;
  std::int64_t next = 0;             // the next stop
  std::int64_t evaluations = 0;
  Clock::time_point start;
  std::vector<double> x;             // the state at t
  // With turns: the slice of its time span, and the time past which it may hand the lane over.
  double slice = 0, slice_end = std::numeric_limits<double>::infinity();
  // A lane without a member: the time and step it repeats.
  double idle_t = 0, idle_h = 0;
  bool shadowing = false;
};

struct Block {
  LaneShape shape;
  Method method;
  int tangents;  // 0, or 1: the variational system

  LaneMethod control;
  int width, n;
  std::unique_ptr<LaneDynamics> dynamics;
  std::unique_ptr<detail::LaneStepper> stepper;
  std::array<Lane, kMaxLanes> lanes;
  std::deque<EnsembleMember> queue;

  bool busy() const {
    for (int l = 0; l < width; ++l)
      if (lanes[l].busy) return true;
    return false;
  }
  bool has_free_lane() const {
    for (int l = 0; l < width; ++l)
      if (!lanes[l].busy) return true;
    return false;
  }
};

class Ensemble {
 public:
  Ensemble(const IntegratorSpec& spec, const MemberSource& next, int width, Turns* turns)
      : spec_(spec), next_(next), width_(width), turns_(turns) {}

  // Blocks are visited by index: a member's continuation may make a new block (block_for) while
  // a loop over them runs.
  void run() {
    for (;;) {
      refill();
      bool stepped = false;
      for (std::size_t i = 0; i < blocks_.size(); ++i) {
        Block& b = *blocks_[i];
        if (!b.busy()) continue;
        round(b);
        stepped = true;
      }
      if (!stepped && source_done_ && !queued() && !(turns_ && turns_->waiting() > 0)) return;
    }
  }

 private:
  // Takes one member waiting for its turn, else from the source: runs it alone when it cannot run
  // in lanes, else queues it for the block of its shape and method. False when neither has one.
  bool pull() { return take(true) != Taken::none; }

  enum class Taken { none, queued, ran };
  Taken take(bool turns_first) {
    EnsembleMember m;
    // A waiting member is taken only into a block with a free lane here (or a new one), so that
    // it does not wait in this worker's queue while another worker's lane could run it.
    const auto fits = [&](const EnsembleMember& w) {
      const Block* b = find_block(kind_of(w));
      return !b || b->has_free_lane();
    };
    if (!(turns_first && turns_ && turns_->take(m, fits))) {
      if (source_done_ || !next_(m)) {
        source_done_ = true;
        return Taken::none;
      }
    }
    if (queue(std::move(m))) return Taken::queued;
    run_alone(spec_, m);
    return Taken::ran;
  }

  // With turns: whether a member waits for a lane: in the shared queue more members of others
  // than the lanes this worker freed since its last refill (the members it gave are in the queue
  // too, behind them), or (then queued here) in the source; members that cannot run in lanes are
  // run on the way.
  bool someone_waiting() {
    if (!turns_) return false;
    if (turns_->waiting() > 2 * given_) return true;
    for (;;) {
      const Taken t = take(false);
      if (t != Taken::ran) return t == Taken::queued;
    }
  }

  // Queues m for the block of its shape, method and tangents (at the front: a continuation);
  // false (m untouched) when it cannot run in lanes.
  bool queue(EnsembleMember&& m, bool front = false) {
    const Kind kind = kind_of(m);
    if (!runs_in_lanes(kind.method) || kind.tangents < 0) return false;
    Block& b = block_for(kind, static_cast<int>(state_size_of(m)));
    if (front) {
      b.queue.push_front(std::move(m));
    } else {
      b.queue.push_back(std::move(m));
    }
    return true;
  }

  // What a member's block is made of: its lane shape, method and tangent vectors.
  struct Kind {
    LaneShape shape;
    Method method;
    int tangents;
  };
  Kind kind_of(const EnsembleMember& m) const {
    return {LaneShape::of(*m.model), resolve_method(*m.model, spec_.method), lane_tangents(m)};
  }

  // The block of that kind here, if there is one yet.
  Block* find_block(const Kind& k) const {
    for (const auto& b : blocks_)
      if (b->shape == k.shape && b->method == k.method && b->tangents == k.tangents) return b.get();
    return nullptr;
  }

  bool queued() const {
    for (const auto& b : blocks_)
      if (!b->queue.empty()) return true;
    return false;
  }

  Block& block_for(const Kind& k, int n) {
    if (Block* b = find_block(k)) return *b;
    const auto& [shape, method, tangents] = k;
    auto b = std::make_unique<Block>();
    b->shape = shape;
    b->method = method;
    b->tangents = tangents;
    b->control = lane_method(method);
    b->width = width_;
    b->n = n;
    b->dynamics = tangents ? make_lane_tangent_dynamics(width_, shape) : make_lane_dynamics(width_, shape);
    b->stepper.reset(new_stepper(width_, method, *b->dynamics, n, spec_));
    blocks_.push_back(std::move(b));
    return *blocks_.back();
  }

  // Free lanes take queued members, pulling from the source while a lane of some block is free
  // and its queue empty (at most a few members a call, so that one thread does not take from the
  // others members it has no lane for); then idle lanes shadow busy ones.
  void refill() {
    given_ = 0;
    for (int pulls = 0;; ++pulls) {
      bool room = blocks_.empty();
      for (std::size_t i = 0; i < blocks_.size(); ++i) {
        Block& b = *blocks_[i];
        for (int l = 0; l < b.width && !b.queue.empty(); ++l) {
          if (b.lanes[l].busy) continue;
          EnsembleMember m = std::move(b.queue.front());
          b.queue.pop_front();
          start(b, l, std::move(m));
        }
        room = room || (b.has_free_lane() && b.queue.empty());
      }
      if (!room || pulls == 2 * width_ || !pull()) break;
    }
    for (std::size_t i = 0; i < blocks_.size(); ++i) shadow_idle(*blocks_[i]);
  }

  // A member starts in lane l: integrate_at's argument checks and first state check, its stops
  // at t0; it may end there.
  void start(Block& b, int l, EnsembleMember&& m) {
    if (m.paused) {
      resume(b, l, std::move(m));
      return;
    }
    Lane& lane = b.lanes[l];
    lane.member = std::move(m);
    lane.busy = true;
    lane.shadowing = false;
    lane.slice_end = std::numeric_limits<double>::infinity();
    lane.start = Clock::now();
    lane.evaluations = 0;
    const IntegratorSpec spec = member_spec(spec_, lane.member);
    try {
      check_arguments(spec, lane.member);
      lane.checks.emplace(*lane.member.model, spec_);
      lane.checks->check_state(lane.member.x0, lane.member.t0);
      // A leg that continues hands its lane over at its end (end()), the others after slices.
      if (turns_ && !lane.member.then && lane.member.count > 0) {
        lane.slice = (lane.member.time(lane.member.count - 1) - lane.member.t0) / kSlicesPerRun;
        if (lane.slice > 0) next_slice(lane);
      }
    } catch (...) {
      end(b, l, std::current_exception());
      return;
    }
    set_lane_model(b, l, lane.member);
    b.stepper->load(l, lane.member.x0.data());
    lane.x = lane.member.x0;
    lane.t = lane.member.t0;
    lane.dt = spec.dt;
    lane.controller = {};
    lane.next = 0;
    reach_stops(b, l);
  }

  // Lane l hands its member over to the shared queue, with what its next step needs.
  void pause(Block& b, int l) {
    Lane& lane = b.lanes[l];
    auto p = std::make_shared<detail::PausedRun>();
    p->checks.emplace(std::move(*lane.checks));
    p->controller = lane.controller;
    p->t = lane.t;
    p->dt = lane.dt;
    p->target = lane.target;
    p->slice = lane.slice;
    p->slice_end = lane.slice_end;
    p->next = lane.next;
    p->evaluations = lane.evaluations;
    p->start = lane.start;
    p->x = std::move(lane.x);
    b.stepper->save_first_stage(l, p->first);
    EnsembleMember m = std::move(lane.member);
    m.paused = std::move(p);
    lane.member = {};
    lane.checks.reset();
    lane.busy = false;
    lane.shadowing = false;
    turns_->give(std::move(m));
    ++given_;
  }

  // The end of the slice the lane's time is in: t0 + k slice, the first past t (none, once the
  // slices are finer than the time's resolution there).
  static void next_slice(Lane& lane) {
    const double t0 = lane.member.t0;
    lane.slice_end = t0 + (std::floor((lane.t - t0) / lane.slice) + 1) * lane.slice;
    if (!(lane.slice_end > lane.t)) lane.slice_end = std::numeric_limits<double>::infinity();
  }

  // A paused member takes lane l up where it stopped.
  void resume(Block& b, int l, EnsembleMember&& m) {
    Lane& lane = b.lanes[l];
    const std::shared_ptr<detail::PausedRun> p = std::move(m.paused);
    lane.member = std::move(m);
    lane.busy = true;
    lane.shadowing = false;
    lane.checks.emplace(std::move(*p->checks));
    lane.controller = p->controller;
    lane.t = p->t;
    lane.dt = p->dt;
    lane.target = p->target;
    lane.slice = p->slice;
    lane.slice_end = p->slice_end;
    lane.next = p->next;
    lane.evaluations = p->evaluations;
    lane.start = p->start;
    lane.x = std::move(p->x);
    set_lane_model(b, l, lane.member);
    b.stepper->load(l, lane.x.data());
    b.stepper->restore_first_stage(l, p->first);
  }

  void set_lane_model(Block& b, int l, const EnsembleMember& m) {
    b.dynamics->set_model(l, *m.model);
    if (b.tangents) b.dynamics->set_quadratures(l, m.tangents.counting, m.tangents.t0);
  }

  // Observes the stops the lane has reached (all with t >= stop); ends it after its last.
  void reach_stops(Block& b, int l) {
    Lane& lane = b.lanes[l];
    const EnsembleMember& m = lane.member;
    try {
      while (lane.next < m.count) {
        lane.target = m.time(lane.next);
        if (lane.t < lane.target) return;
        m.observe(lane.t, lane.x);
        ++lane.next;
      }
    } catch (...) {
      end(b, l, std::current_exception());
      return;
    }
    end(b, l, nullptr);
  }

  // The member of lane l ends, with its stats or its error; the lane is free.
  void end(Block& b, int l, std::exception_ptr error) {
    Lane& lane = b.lanes[l];
    lane.busy = false;
    RunStats stats;
    if (!error) {
      stats = lane.checks->stats;
      stats.rhs_evals = lane.evaluations;
      stats.seconds = std::chrono::duration<double>(Clock::now() - lane.start).count();
    }
    EnsembleMember m = std::move(lane.member);
    lane.member = {};
    lane.checks.reset();
    m.finish(stats, error);
    // The continuation goes first in its block's queue: the next refill starts it in this lane
    // when it is of this block.
    EnsembleMember next;
    if (error || !m.then || !m.then(next)) return;
    if (someone_waiting()) {
      turns_->give(std::move(next));
      ++given_;
      return;
    }
    if (!queue(std::move(next), true)) run_alone(spec_, next);
  }

  // Idle lanes take the state, model, time and step of a busy lane, once.
  void shadow_idle(Block& b) {
    int busy = -1;
    for (int l = 0; l < b.width && busy < 0; ++l)
      if (b.lanes[l].busy) busy = l;
    if (busy < 0) return;
    const Lane& src = b.lanes[busy];
    for (int l = 0; l < b.width; ++l) {
      Lane& lane = b.lanes[l];
      if (lane.busy || lane.shadowing) continue;
      set_lane_model(b, l, src.member);
      b.stepper->load(l, src.x.data());
      lane.idle_t = src.t;
      lane.idle_h = src.dt;
      lane.shadowing = true;
    }
  }

  // One trial step of every lane of the block, and each busy lane's verdict (Loop::controlled).
  void round(Block& b) {
    const int W = b.width;
    double t[kMaxLanes], h[kMaxLanes], err[kMaxLanes];
    bool cut[kMaxLanes] = {};
    for (int l = 0; l < W; ++l) {
      const Lane& lane = b.lanes[l];
      if (!lane.busy) {
        t[l] = lane.idle_t;
        h[l] = lane.idle_h;
        continue;
      }
      const double step = std::min(lane.dt, lane.target - lane.t);
      cut[l] = step < lane.dt;
      t[l] = lane.t;
      h[l] = step;
    }
    unsigned singular = 0;
    detail::LaneSingular where[kMaxLanes];
    const unsigned fresh = b.stepper->step(t, h, err, singular, where);

    unsigned accepted = 0;
    double next_dt[kMaxLanes] = {};
    for (int l = 0; l < W; ++l) {
      Lane& lane = b.lanes[l];
      if (!lane.busy) continue;
      const unsigned bit = 1u << l;
      if (singular & bit) {
        // What Dynamics throws there for this lane alone.
        const LanePivot& p = where[l].pivot;
        const detail::LostPivot lost(p.dof, p.pivot, p.diagonal, p.scale);
        end(b, l, std::make_exception_ptr(SingularMassMatrix(*lane.member.model, lost, where[l].x, where[l].t)));
        continue;
      }
      lane.evaluations += b.stepper->stages() - 1 + ((fresh & bit) ? 1 : 0);
      const rk::Verdict v = rk::control(b.control.control, b.control.embedded_order, err[l], h[l], lane.controller);
      if (v.accepted) {
        accepted |= bit;
        next_dt[l] = v.dt;
        continue;
      }
      ++lane.checks->stats.rejected;
      lane.dt = v.dt;
      try {
        lane.checks->check_dt(lane.t, lane.dt);
      } catch (...) {
        end(b, l, std::current_exception());
      }
    }
    b.stepper->accept(accepted);
    for (int l = 0; l < W; ++l) {
      if (!(accepted >> l & 1u)) continue;
      Lane& lane = b.lanes[l];
      const double t_new = lane.t + h[l];
      b.stepper->read(l, lane.x.data());
      try {
        lane.checks->check_state(lane.x, t_new);
        lane.t = cut[l] ? lane.target : t_new;
        lane.dt = cut[l] ? std::max(lane.dt, next_dt[l]) : next_dt[l];
        lane.checks->count_step(lane.t);
      } catch (...) {
        end(b, l, std::current_exception());
        continue;
      }
      reach_stops(b, l);
      if (!lane.busy || lane.t < lane.slice_end) continue;
      next_slice(lane);
      if (someone_waiting()) pause(b, l);
    }
  }

  const IntegratorSpec& spec_;
  const MemberSource& next_;
  int width_;
  Turns* turns_;
  std::size_t given_ = 0;  // members this worker gave the shared queue since its last refill
  bool source_done_ = false;
  std::vector<std::unique_ptr<Block>> blocks_;
};

// The smallest width of 1, 2 and `lanes` that holds `members`.
int width_for(int members, int lanes) {
  if (members <= 1) return 1;
  if (members <= 2 && lanes >= 2) return 2;
  return lanes;
}

}  // namespace

bool runs_in_lanes(Method method) {
  switch (method) {
    case Method::verner65:
    case Method::verner87:
    case Method::verner98:
    case Method::dop853: return true;
    default: return false;
  }
}

int ensemble_lanes() {
  const char* env = std::getenv("CARDAN_LANES");
  if (!env || !*env) return lanes_available(4) ? 4 : 2;
  const std::string v = env;
  if (v != "1" && v != "2" && v != "4")
    throw std::invalid_argument("CARDAN_LANES=" + v + ": the lane width is 1, 2 or 4");
  const int w = std::stoi(v);
  if (w > 1 && !lanes_available(w))
    throw std::invalid_argument("CARDAN_LANES=" + v + ": this CPU has no AVX2, so it runs lanes of 1 or 2");
  return w;
}

std::vector<int> ensemble_workers(int cores, std::size_t jobs, int lanes) {
  cores = std::max(1, cores);
  if (lanes <= 1 || jobs <= static_cast<std::size_t>(cores)) {
    const int n = lanes <= 1 ? balanced_workers(cores, jobs) : static_cast<int>(jobs);
    return std::vector<int>(static_cast<std::size_t>(std::max(1, n)), 1);
  }
  const std::size_t blocks = (jobs + static_cast<std::size_t>(lanes) - 1) / static_cast<std::size_t>(lanes);
  if (blocks > static_cast<std::size_t>(4 * cores)) return std::vector<int>(static_cast<std::size_t>(balanced_workers(cores, blocks)), lanes);
  std::vector<int> widths(jobs / static_cast<std::size_t>(lanes), lanes);
  if (const int rest = static_cast<int>(jobs % static_cast<std::size_t>(lanes))) widths.push_back(width_for(rest, lanes));
  while (static_cast<int>(widths.size()) < cores && widths.front() > 1) {
    const int half = widths.front() / 2;
    widths.front() = half;
    widths.insert(widths.begin(), half);
    std::sort(widths.begin(), widths.end(), std::greater<>());
  }
  return widths;
}

namespace {

void run_worker(const IntegratorSpec& spec, const MemberSource& next, int lanes, Turns* turns) {
  if (lanes <= 1) {
    for (EnsembleMember m; next(m); m = {}) run_alone(spec, m);
    return;
  }
  if (!lanes_available(lanes)) throw std::invalid_argument("ensemble: " + std::to_string(lanes) + " lanes do not run here");
  Ensemble(spec, next, lanes, turns).run();
}

}  // namespace

void integrate_ensemble(const IntegratorSpec& spec, const MemberSource& next, int lanes) {
  run_worker(spec, next, lanes, nullptr);
}

EnsemblePlan plan_ensemble(int cores, std::size_t jobs, int lanes, int threads) {
  EnsemblePlan plan;
  cores = std::max(1, cores);
  const auto lanes_of = [&](std::size_t workers) { return workers * static_cast<std::size_t>(std::max(1, lanes)); };
  const auto take_turns = [&](std::size_t workers) { return lanes > 1 && jobs > lanes_of(workers) && jobs <= 4 * lanes_of(workers); };
  if (threads > 0) {
    plan.widths.assign(static_cast<std::size_t>(threads), lanes);
    plan.turns = take_turns(static_cast<std::size_t>(threads));
  } else if (take_turns(static_cast<std::size_t>(cores))) {
    plan.widths.assign(static_cast<std::size_t>(cores), lanes);
    plan.turns = true;
  } else {
    plan.widths = ensemble_workers(cores, jobs, lanes);
  }
  return plan;
}

void integrate_ensembles(const IntegratorSpec& spec, const MemberSource& next, const EnsemblePlan& plan) {
  for (int w : plan.widths)
    if (w > 1 && !lanes_available(w)) throw std::invalid_argument("ensemble: " + std::to_string(w) + " lanes do not run here");
  Turns turns;
  Turns* shared = plan.turns ? &turns : nullptr;
  run_parallel(plan.widths.size(), static_cast<int>(plan.widths.size()),
               [&](std::size_t w) { run_worker(spec, next, plan.widths[w], shared); });
}

}  // namespace cardan
