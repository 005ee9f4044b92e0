// Ensembles: many trajectories integrated together on one thread, one per lane of a vector
// register (4 doubles with AVX2, 2 with SSE2): sweep values, and the chunks of the strobe maps of
// an attractor search's starts (docs/ensembles.md).
//
// The dynamics and the Runge-Kutta stages run on lane vectors (model/lane_dynamics.hpp,
// lane_stepper.hpp), while each lane keeps what the scalar stepping loop keeps for one
// trajectory: its time, step size, controller, cached first stage, stop times and checks. A lane
// whose step is rejected tries again alone (its new step size), the others go on; a lane whose
// trajectory ends (its last stop, or an error) takes the next member. So every member's
// observations, stats and error are bit for bit those of integrate_at for it alone, whatever the
// lane width, the other members or the thread.
//
// A member may integrate the variational system instead (tangent_system.hpp: one tangent vector
// and MEGNO's quadratures, for chains of up to three links, in lanes too), start with a trial step
// of its own, and continue in its lane with a member it makes when it ends (the next period of a
// chaos indicator, renormalised: chaos/megno.hpp).
//
// Lanes need one of cardan's explicit embedded Runge-Kutta pairs (runs_in_lanes); members of
// other methods (or of more tangent vectors or links) are integrated one at a time by
// integrate_at (integrate_extended_at) on the same thread.
//
// Members that outnumber the lanes of all workers by up to 4 times take turns in them
// (EnsemblePlan::turns): a member gives up its lane after each 1/32 of its time span, or at the end
// of a leg that continues, when another member waits, and the next lane free on any worker takes
// it up where it stopped, with its step size, controller and first stage. Nine sweep values on two
// workers of 4 lanes then take 9/8 of the time of eight, not twice it; the bytes are the same.
#pragma once

#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <vector>

#include "integrate/integrate.hpp"
#include "integrate/tangent_system.hpp"
#include "model/model.hpp"
#include "scene/spec.hpp"

namespace cardan {

namespace detail {
struct PausedRun;  // a member's run between its turns in a lane (ensemble.cpp)
}

// One trajectory: what integrate_at takes, and what to do when it ends.
struct EnsembleMember {
  std::shared_ptr<const Model> model;
  std::vector<double> x0;
  double t0 = 0;
  std::int64_t count = 0;                      // stops
  std::function<double(std::int64_t)> time;    // stop i of count, ascending, >= t0
  Observer observe;                            // at each stop, as integrate_at
  // Called once when the member ends: its stats and no error, or an empty RunStats and the error
  // that stopped it (integrate_at's exception; what was observed before stays observed). Must not throw.
  std::function<void(const RunStats&, std::exception_ptr)> finish;
  // Optional. With vectors > 0 the member integrates TangentSystem(*model, tangents), and x0 and
  // the observed states are its state s (tangent_state_size entries).
  TangentSpec tangents;
  // The first trial step, when > 0; else the integrator's dt.
  double dt = 0;
  // Optional, called after a finish without error: fills in the member that continues it (returns
  // true), which goes before every other member of its block, so the lane just freed takes it
  // when it is of the same block (with turns, it may wait for its turn instead: EnsemblePlan); or
  // returns false. Must not throw.
  std::function<bool(EnsembleMember&)> then;
  // Set by the ensemble while the member waits for its next turn in a lane; leave it empty.
  std::shared_ptr<detail::PausedRun> paused;
};

// Fills in the next member and returns true, or returns false when none is left. Ensembles on
// several threads may share one source: it must be safe to call from them at once.
using MemberSource = std::function<bool(EnsembleMember&)>;

// Whether a (resolved) method runs in lanes: verner65, verner87, verner98 and dop853 (so also
// "auto" where it means verner87). The others (rk4, adams_bashforth_moulton, dopri5, cash_karp54,
// fehlberg78, bulirsch_stoer, rosenbrock4) run one trajectory at a time.
bool runs_in_lanes(Method method);

// The lane width ensembles take: CARDAN_LANES (1, 2 or 4) when it is set, else the widest this
// machine runs (4 on a CPU with AVX2, else 2). Throws std::invalid_argument naming CARDAN_LANES
// when it is not 1, 2 or 4, or asks for a width this CPU cannot run.
int ensemble_lanes();

// The lane width of each worker for `jobs` members of about equal length on `cores` cores with
// at most `lanes` lanes each (ensemble.cpp explains the choice). Width 1 workers run members one
// at a time.
std::vector<int> ensemble_workers(int cores, std::size_t jobs, int lanes);

// Integrates every member `next` gives, on this thread, `lanes` (1, 2 or 4, available) at a time.
void integrate_ensemble(const IntegratorSpec& spec, const MemberSource& next, int lanes);

// The workers for `jobs` members of about equal length: `threads` workers of `lanes` lanes when
// threads > 0, else one of `lanes` lanes a core when the jobs outnumber the cores' lanes by up to
// 4 times, else ensemble_workers. `turns` when lanes > 1 and the jobs outnumber the workers'
// lanes by up to 4 times: they then take turns in them (the top of this file).
struct EnsemblePlan {
  std::vector<int> widths;
  bool turns = false;
};
EnsemblePlan plan_ensemble(int cores, std::size_t jobs, int lanes, int threads = 0);

// The share of `jobs` jobs done, as each job's own share in thousandths: what a progress line shows
// when the jobs end together (members taking turns). Not synchronised: callers hold their lock.
class SharedProgress {
 public:
  explicit SharedProgress(std::size_t jobs) : part_(jobs, 0) {}
  static std::int64_t thousandths(std::int64_t done, std::int64_t total) { return 1000 * done / total; }
  std::int64_t part(std::size_t k) const { return part_[k]; }
  // Job k is at m thousandths of its own; true when the whole has grown by a thousandth since it
  // last did.
  bool set(std::size_t k, std::int64_t m) {
    sum_ += m - part_[k];
    part_[k] = m;
    const std::int64_t whole = sum_ / static_cast<std::int64_t>(part_.size());
    if (whole <= told_) return false;
    told_ = whole;
    return true;
  }
  double fraction() const { return static_cast<double>(sum_ / static_cast<std::int64_t>(part_.size())) / 1000.0; }

 private:
  std::vector<std::int64_t> part_;
  std::int64_t sum_ = 0, told_ = 0;
};

// Integrates every member `next` gives on plan.widths.size() threads, worker w with
// plan.widths[w] lanes (each available). `next` must be safe to call from them at once.
void integrate_ensembles(const IntegratorSpec& spec, const MemberSource& next, const EnsemblePlan& plan);

}  // namespace cardan
