#include "output/trajectory_csv.hpp"

#include "io/format.hpp"
#include "model/energy.hpp"

namespace cardan::io {

TrajectoryCsv::TrajectoryCsv(std::ostream& out, const Model& model, const Provenance& provenance,
                             const std::string& first_columns, bool derived)
    : out_(out), model_(model), derived_(derived) {
  out_ << first_columns;
  for (const auto& n : model.state_names()) out_ << ',' << n;
  out_ << (derived ? ",jacobi,energy,drive_torque,dLdt\n" : "\n");
  out_ << csv_comment_lines(provenance);
}

void TrajectoryCsv::row(double t, std::span<const double> x, const std::string& prefix) {
  std::string line = prefix + format_double(t);
  for (double v : x) (line += ',') += format_double(v);
  if (derived_) {
    const int d = model_.dofs();
    const Energies e = energies(model_, x.subspan(0, d), x.subspan(d, d), t);
    for (double v : {e.h, e.energy(), e.drive_torque, e.dLdt}) (line += ',') += format_double(v);
  }
  line += '\n';
  out_ << line;
}

}  // namespace cardan::io
