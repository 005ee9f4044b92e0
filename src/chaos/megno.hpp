// MEGNO, the Mean Exponential Growth factor of Nearby Orbits (Cincotta & Simo 2000), in the form
// REBOUND and ChaosTools compute: for one tangent vector v(t) of the orbit, counted from t0,
//
//   Y(t)   = 2 / (t - t0) int_t0^t (|v|'(s) / |v|(s)) (s - t0) ds,
//   <Y>(t) = 1 / (t - t0) int_t0^t Y(s) ds.
//
// <Y> -> 2 on quasi-periodic orbits, -> 0 on stable periodic ones and on orbits damped to rest,
// and grows like lambda (t - t0) / 2 on chaotic ones (lambda the largest Lyapunov exponent).
// Dimensionless. docs/chaos.md gives the verdict threshold and how it was checked.
#pragma once

#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <vector>

#include "chaos/tangent_flow.hpp"
#include "integrate/integrate.hpp"
#include "model/model.hpp"

namespace cardan::chaos {

struct Megno {
  double mean = 0;                  // <Y> at the end
  double largest = 0;               // 1/s: ln|v(t)| / (t - t0) of the same vector (Benettin with K = 1)
  double time = 0;                  // s counted, t - t0
  std::int64_t periods = 0;         // counted
  std::int64_t evaluations = 0;     // of (F, J v), the transient's too
  std::vector<double> running;      // <Y> at the end of each counted period
};

// MEGNO of the orbit from x0 at t = 0: `transient` drive periods first, in which the tangent vector
// aligns and nothing is counted, then `periods` counted (t0 = transient T). The tangent vector is
// renormalised at the end of every period. Throws NumericalError on numerical trouble and
// std::invalid_argument for omega = 0 (no drive period), periods < 1 or transient < 0.
Megno megno(const Model& model, const IntegratorSpec& integrator, const std::vector<double>& x0, std::int64_t periods,
            std::int64_t transient, const Progress& progress = {});

// One orbit of megno_ensemble.
struct MegnoJob {
  std::shared_ptr<const Model> model;
  std::vector<double> x0;
  std::int64_t periods = 0, transient = 0;
};

struct MegnoEnsembleOptions {
  int threads = 0;  // workers (0: plan_ensemble over all cores)
  int lanes = 0;    // lane width (0: ensemble_lanes())
  // After a failure, start no later job and stop the later ones running (their results stay empty
  // and unreported); earlier jobs run on, so failures[] names the same first failing job whatever
  // the lanes, threads or timing.
  bool stop_on_failure = false;
  bool keep_running = false;     // fill Megno::running (200 periods: 1.6 kB a job)
  std::function<void(std::size_t done, std::size_t total)> progress;  // after each job, serialised
  // The share of all jobs' periods done (jobs weighted alike), at each thousandth; serialised.
  std::function<void(double fraction)> periods_progress;
};

// megno() of every job, on ensembles (integrate/ensemble.hpp): each period of each orbit is a
// member, renormalised when it ends and continued in its lane, so the orbits run `lanes` at a time
// on each worker, and each result (every number, the running <Y>, the evaluations) is bit for bit
// megno() of that job alone, whatever the lanes, threads or other jobs. failures[i] holds job i's
// exception (its result is then empty).
std::vector<Megno> megno_ensemble(const std::vector<MegnoJob>& jobs, const IntegratorSpec& integrator,
                                  std::vector<std::exception_ptr>& failures, const MegnoEnsembleOptions& options = {});
// The same for `count` jobs made when a worker takes them (job(i) may throw: job i's failure), so
// a scan holds only the orbits it runs. job must be safe to call from several threads at once.
std::vector<Megno> megno_ensemble(std::size_t count, const std::function<MegnoJob(std::size_t)>& job,
                                  const IntegratorSpec& integrator, std::vector<std::exception_ptr>& failures,
                                  const MegnoEnsembleOptions& options = {});

}  // namespace cardan::chaos
