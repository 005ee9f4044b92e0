// Shared helpers for the simulator tests: random models and states, tolerance checks.
#pragma once

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "model/model.hpp"
#include "runs/runs.hpp"
#include "scene/spec.hpp"

namespace cardan::test {

// Whether two doubles have the same bits (NaN payloads and signed zeros included).
inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The scene's [poincare] map, through the runs layer as every command computes it.
inline MapPoints scene_map(const SceneSpec& scene) {
  runs::RunPlan plan;
  plan.scene.map = true;
  const runs::Results r = runs::SceneRuns(scene).run(plan);
  r.scene->rethrow();
  return r.scene->map;
}

// The maps of the sweep's values (of a shard) on `threads` threads.
inline std::vector<runs::Record> sweep_maps(const SceneSpec& scene, int threads, runs::Shard shard = {}) {
  runs::RunPlan plan;
  plan.sweep.map = true;
  runs::RunOptions o;
  o.threads = threads;
  o.shard = shard;
  return runs::SceneRuns(scene).run(plan, o).sweep;
}

// A random, physically valid chain of n links (I1 != I2 unless axisymmetric).
inline Model random_model(std::mt19937_64& rng, int n, Kinematics kin, bool axisymmetric, bool damped = true) {
  std::uniform_real_distribution<double> u(0.2, 2.0);
  ModelSpec spec;
  spec.kinematics = kin;
  spec.gravity = 9.81;
  spec.omega = u(rng) * 1.5;
  spec.psi0 = u(rng);
  for (int i = 0; i < n; ++i) {
    LinkSpec l;
    l.mass = u(rng);
    l.length = u(rng);
    l.com = l.length * u(rng) / 2.0;
    const double I1 = u(rng) * 0.3, I2 = axisymmetric ? I1 : u(rng) * 0.3;
    l.inertia = {I1, I2, std::min(I1 + I2, u(rng) * 0.2)};
    l.stiffness = u(rng);
    l.damping = damped ? 0.1 * u(rng) : 0.0;
    spec.links.push_back(l);
  }
  return Model::compile(spec);
}

inline std::vector<double> random_state(std::mt19937_64& rng, const Model& model) {
  std::uniform_real_distribution<double> angle(-1.2, 1.2), rate(-2.0, 2.0);
  std::vector<double> x(model.state_size());
  for (int i = 0; i < model.dofs(); ++i) {
    x[i] = angle(rng);
    x[model.dofs() + i] = rate(rng);
  }
  return x;
}

// |a - b| <= tol * max(1, |a|, |b|)
inline bool close(double a, double b, double tol) {
  return std::abs(a - b) <= tol * std::max({1.0, std::abs(a), std::abs(b)});
}

}  // namespace cardan::test
