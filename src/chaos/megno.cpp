// MEGNO (megno.hpp) on the variational system of tangent_flow.hpp with one vector. Y needs the log
// growth rate of v at every instant, not only at the period ends where v is renormalised, so its
// quadratures (w = ln|v|, u = int w, p = int u / tau: tangent_flow.hpp) are integrated with the
// orbit, in the same state and under the same error control, and
// <Y>(t) = 2 (u - p) / tau. The renormalisations' ln|v| sum gives the largest exponent on the way.
//
// One orbit is a MegnoRun: each drive period an ensemble member (integrate/ensemble.hpp) from the
// state the last one left, at the mean accepted step of the last as its first trial step, as
// TangentFlow advances; when it ends, the tangent vector is renormalised and the next period
// continues in the same lane. megno() runs one orbit alone, megno_ensemble many in lanes, on
// the same code.
#include "chaos/megno.hpp"

#include <atomic>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "integrate/ensemble.hpp"
#include "integrate/poincare.hpp"
#include "model/lane_dynamics.hpp"

namespace cardan::chaos {

namespace {

class MegnoRun : public std::enable_shared_from_this<MegnoRun> {
 public:
  using Ended = std::function<void(Megno&&, std::exception_ptr)>;

  MegnoRun(std::shared_ptr<const Model> model, const IntegratorSpec& integrator, const std::vector<double>& x0,
           std::int64_t periods, std::int64_t transient)
      : model_(std::move(model)), integrator_(integrator), periods_(periods), transient_(transient) {
    if (periods < 1) throw std::invalid_argument("MEGNO: periods must be >= 1 (got " + std::to_string(periods) + ")");
    if (transient < 0) throw std::invalid_argument("MEGNO: transient must be >= 0 (got " + std::to_string(transient) + ")");
    s_ = detail::start_state(*model_, x0, 1);  // TangentFlow's checks and its start
    T_ = drive_period(*model_);
    n4_ = static_cast<std::size_t>(model_->state_size());
  }

  bool done() const { return n_ == transient_ + periods_; }

  // The next period as a member, which holds this run; `ended` is told the result when the orbit
  // is done, or the error that stopped it.
  void member(EnsembleMember& m, const Ended& ended) {
    if (n_ == transient_) {
      tangents_.counting = true;
      tangents_.t0 = t_;
      std::fill(s_.end() - 3, s_.end(), 0.0);
    }
    const double t_next = static_cast<double>(n_ + 1) * T_;
    m.model = model_;
    m.x0 = s_;
    m.t0 = t_;
    m.count = 1;
    m.time = [t_next](std::int64_t) { return t_next; };
    const std::shared_ptr<MegnoRun> self = shared_from_this();
    m.observe = [self](double, std::span<const double> s) { std::copy(s.begin(), s.end(), self->s_.begin()); };
    m.tangents = tangents_;
    m.dt = integrator_.dt;
    m.finish = [self, t_next, ended](const RunStats& stats, std::exception_ptr error) {
      if (error) {
        self->failed_ = true;
        ended(Megno{}, std::move(error));
        return;
      }
      self->period_done(stats, t_next);
      if (self->done()) ended(std::move(self->out_), nullptr);
    };
    m.then = [self, ended](EnsembleMember& next) {
      if (self->done() || self->failed_ || (self->first_failed_ && self->index_ > self->first_failed_->load())) return false;
      self->member(next, ended);
      return true;
    };
  }

  // This is orbit `index` of an ensemble; no more periods once an earlier orbit has failed
  // (first_failed below index).
  void stop_after(std::size_t index, const std::atomic<std::size_t>* first_failed) {
    index_ = index;
    first_failed_ = first_failed;
  }
  Progress progress;
  bool keep_running = true;  // Megno::running

 private:
  // TangentFlow::advance's end and megno()'s loop body.
  void period_done(const RunStats& stats, double t_next) {
    out_.evaluations += stats.rhs_evals;
    detail::next_first_step(*model_, integrator_, stats, t_, t_next);
    t_ = t_next;
    const double log_r = detail::renormalise_tangents(s_.data() + n4_, static_cast<int>(n4_), 1)[0];
    if (n_ >= transient_) {
      log_growth_ += log_r;
      if (keep_running) out_.running.push_back(detail::megno_of(&s_[2 * n4_], t_ - tangents_.t0));
    }
    ++n_;
    if (progress) progress(n_, transient_ + periods_);
    if (done()) {
      out_.mean = detail::megno_of(&s_[2 * n4_], t_ - tangents_.t0);
      out_.time = static_cast<double>(periods_) * T_;
      out_.largest = log_growth_ / out_.time;
      out_.periods = periods_;
    }
  }

  std::shared_ptr<const Model> model_;
  IntegratorSpec integrator_;
  std::int64_t periods_, transient_;
  double T_ = 0;
  std::size_t n4_ = 0;
  std::vector<double> s_;
  double t_ = 0;
  std::int64_t n_ = 0;
  TangentSpec tangents_{1, false, 0.0};
  double log_growth_ = 0;
  bool failed_ = false;
  std::size_t index_ = 0;
  const std::atomic<std::size_t>* first_failed_ = nullptr;
  Megno out_;
};

}  // namespace

Megno megno(const Model& model, const IntegratorSpec& integrator, const std::vector<double>& x0, std::int64_t periods,
            std::int64_t transient, const Progress& progress) {
  auto run = std::make_shared<MegnoRun>(std::make_shared<const Model>(model), integrator, x0, periods, transient);
  run->progress = progress;
  Megno out;
  std::exception_ptr error;
  bool given = false;
  const MemberSource source = [&](EnsembleMember& m) {
    if (given) return false;
    given = true;
    run->member(m, [&](Megno&& result, std::exception_ptr e) {
      out = std::move(result);
      error = std::move(e);
    });
    return true;
  };
  integrate_ensemble(integrator, source, 1);
  if (error) std::rethrow_exception(error);
  return out;
}

std::vector<Megno> megno_ensemble(const std::vector<MegnoJob>& jobs, const IntegratorSpec& integrator,
                                  std::vector<std::exception_ptr>& failures, const MegnoEnsembleOptions& options) {
  return megno_ensemble(jobs.size(), [&](std::size_t i) { return jobs[i]; }, integrator, failures, options);
}

std::vector<Megno> megno_ensemble(std::size_t N, const std::function<MegnoJob(std::size_t)>& job,
                                  const IntegratorSpec& integrator, std::vector<std::exception_ptr>& failures,
                                  const MegnoEnsembleOptions& options) {
  std::vector<Megno> out(N);
  failures.assign(N, nullptr);
  std::mutex mutex;
  std::size_t next = 0, finished = 0;
  std::atomic<std::size_t> first_failed{N};  // with stop_on_failure: the first job that failed
  SharedProgress periods(N);  // each job's periods done, for periods_progress
  auto advance = [&](std::size_t k, std::int64_t m) {  // with the mutex held
    if (options.periods_progress && periods.set(k, m)) options.periods_progress(periods.fraction());
  };
  auto periods_done = [&](std::size_t k, std::int64_t done, std::int64_t total) {
    std::lock_guard lock(mutex);
    advance(k, SharedProgress::thousandths(done, total));
  };
  auto ended = [&](std::size_t k, Megno&& result, std::exception_ptr error) {
    std::lock_guard lock(mutex);
    advance(k, 1000);  // a job that failed is done too
    if (error) {
      failures[k] = std::move(error);
      if (options.stop_on_failure && k < first_failed.load()) first_failed = k;
    } else {
      out[k] = std::move(result);
    }
    ++finished;
    if (options.progress) options.progress(finished, N);
  };
  const MemberSource source = [&](EnsembleMember& m) {
    for (;;) {
      std::size_t k;
      {
        std::lock_guard lock(mutex);
        if (next == N || next > first_failed.load()) return false;
        k = next++;
      }
      try {
        MegnoJob j = job(k);
        auto run = std::make_shared<MegnoRun>(std::move(j.model), integrator, j.x0, j.periods, j.transient);
        run->stop_after(k, &first_failed);
        run->keep_running = options.keep_running;
        if (options.periods_progress)
          run->progress = [&periods_done, k](std::int64_t done, std::int64_t total) { periods_done(k, done, total); };
        run->member(m, [&ended, k](Megno&& result, std::exception_ptr e) { ended(k, std::move(result), std::move(e)); });
        return true;
      } catch (const std::exception&) {
        ended(k, Megno{}, std::current_exception());
      }
    }
  };
  // Members whose method does not run in lanes run alone in the workers' ensembles.
  const int lanes = options.lanes > 0 ? options.lanes : ensemble_lanes();
  if (lanes > 1 && !lanes_available(lanes))
    throw std::invalid_argument("MEGNO: " + std::to_string(lanes) + " lanes do not run on this CPU");
  integrate_ensembles(integrator, source,
                      plan_ensemble(static_cast<int>(std::thread::hardware_concurrency()), N, lanes, options.threads));
  return out;
}

}  // namespace cardan::chaos
