// `cardan bench`, in five benchmarks (bench_rhs.cpp, bench_workprecision.cpp, bench_maps.cpp,
// bench_ensemble.cpp, bench_lyapunov.cpp):
//   cardan bench --rhs                 ns per right-hand-side evaluation, 1, 2 and 5 links
//   cardan bench SCENE [--methods ...] work-precision: error, evaluations, steps, time per method
//                                      and tolerance against a far tighter reference
//   cardan bench SCENE --maps          the scene's Poincare maps at its tolerance against maps at a
//                                      --tighten times tighter one: point by point, region, density
//   cardan bench --ensemble [SCENE]    a sweep's throughput on one thread, one value at a time
//                                      against values in vector lanes (bench_ensemble.cpp)
//   cardan bench --lyapunov [SCENE]    the largest Lyapunov exponent and a MEGNO scan cell against
//                                      the plain orbit at the same tolerance (bench_lyapunov.cpp)
#pragma once

#include <string>
#include <vector>

#include "app/cli.hpp"

namespace cardan::app {

struct BenchOptions {
  SceneArgs scene;
  bool rhs = false;
  std::vector<std::string> methods;
  std::vector<double> tolerances{1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12};
  std::vector<double> dts{0.04, 0.02, 0.01, 0.005};
  std::string json, csv, plot;
  int repeats = 5;
  bool maps = false;             // --maps: the Poincare maps against a tighter tolerance
  bool ensemble = false;         // --ensemble: sweep throughput, lanes against one value at a time
  double tighten = 100;
  int replicas = 1;
  int bins = 16;
  std::string plane;
  bool lyapunov = false;         // --lyapunov: the chaos indicators against the plain orbit
  std::int64_t periods = 1000;   // --lyapunov: drive periods of the exponent runs
  std::int64_t cell_periods = 200;
};

void run_rhs_bench(const BenchOptions& o);
void run_workprecision_bench(const BenchOptions& o);
void run_maps_bench(const BenchOptions& o);
void run_ensemble_bench(const BenchOptions& o);
void run_lyapunov_bench(const BenchOptions& o);

// The median of a sample (the middle value, or the mean of the two middle ones).
double median(std::vector<double> v);

}  // namespace cardan::app
