// cardan against independent reference trajectories (tests/reference: a symbolic Lagrangian in
// sympy integrated by scipy's DOP853 at 1e-13; see its README). Through the real scene loader.
#include <catch2/catch.hpp>

#include "helpers.hpp"

#include <fstream>
#include <sstream>

#include "integrate/integrate.hpp"
#include "integrate/time_grid.hpp"
#include "integrate/poincare.hpp"
#include "model/energy.hpp"
#include "scene/scene.hpp"

using namespace cardan;

namespace {

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i) if (columns[i] == name) return static_cast<int>(i);
    FAIL("no column " << name);
    return -1;
  }
};

Table read_csv(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  Table t;
  std::string line, cell;
  std::getline(in, line);
  std::istringstream header(line);
  while (std::getline(header, cell, ',')) t.columns.push_back(cell);
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::vector<double> v;
    while (std::getline(row, cell, ',')) v.push_back(std::stod(cell));
    t.rows.push_back(v);
  }
  return t;
}

const std::string kDir = std::string(CARDAN_SOURCE_DIR) + "/tests/reference/";

}  // namespace

TEST_CASE("trajectories match the independent references to 1e-6 rad at every sample", "[reference]") {
  for (const char* name : {"ref_single", "ref_single_damped", "ref_double_gimbal", "ref_double_hooke", "ref_triple"}) {
    const SceneSpec scene = load_scene(kDir + name + ".toml");
    REQUIRE(scene.integrator.rtol == 1e-12);
    const Model model = Model::compile(scene.model);
    const Table ref = read_csv(kDir + name + ".csv");
    const auto times = sample_times(scene.simulation.t_end, scene.simulation.sample_dt);
    REQUIRE(times.size() == ref.rows.size());
    const int jacobi = ref.column("jacobi"), energy = ref.column("energy");
    double worst = 0, worst_h = 0;
    std::size_t i = 0;
    const int d = model.dofs();
    integrate_at(model, scene.integrator, initial_state(model, scene.initial), 0.0, times,
                 [&](double t, std::span<const double> x) {
                   const auto& r = ref.rows[i++];
                   CHECK(t == Approx(r[0]).margin(1e-12));
                   for (int k = 0; k < d; ++k) worst = std::max(worst, std::abs(x[k] - r[1 + k]));
                   const Energies e = energies(model, x.subspan(0, d), x.subspan(d, d), t);
                   worst_h = std::max({worst_h, std::abs(e.h - r[jacobi]), std::abs(e.energy() - r[energy])});
                 });
    INFO(name << ": largest angle difference " << worst << " rad, energy difference " << worst_h);
    CHECK(worst < 1e-6);
    CHECK(worst_h < 1e-6);
  }
}

TEST_CASE("stroboscopic points match the independent reference to 1e-7 rad over 16 periods", "[reference][poincare]") {
  const SceneSpec scene = load_scene(kDir + "strobe_double.toml");
  const Table ref = read_csv(kDir + "strobe_double.csv");
  for (const char* method : {"dopri5", "verner87"}) {
    SceneSpec s = load_scene(kDir + "strobe_double.toml", {std::string("integrator.method=\"") + method + "\""});
    const MapPoints points = test::scene_map(s);
    REQUIRE(points.count() == static_cast<std::int64_t>(ref.rows.size()));
    double worst = 0;
    for (std::int64_t i = 0; i < points.count(); ++i) {
      const auto row = points.row(i);
      CHECK(row[0] == ref.rows[i][0]);
      CHECK(row[1] == Approx(ref.rows[i][1]).epsilon(1e-15));
      for (int k = 0; k < 4; ++k) worst = std::max(worst, std::abs(row[2 + k] - ref.rows[i][2 + k]));
    }
    INFO(method << ": largest strobe angle difference " << worst);
    CHECK(worst < 1e-7);
  }
}
