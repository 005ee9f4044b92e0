#include "scene/parameters.hpp"

#include <stdexcept>

#include "scene/readers.hpp"
#include "scene/table_reader.hpp"

namespace cardan {

namespace {

const char* const kHelp =
    "a sweep or scan sets one of model.gravity, model.omega, model.psi0, "
    "model.link[i].{mass, length, com, stiffness, damping, radius, inertia[j]}, "
    "initial.{phi, theta, dphi, dtheta}[i] (i a link index or *)";

// "[3]" or "[*]" at the front of `s` -> index (-1 for *); advances s.
bool take_index(std::string_view& s, int& index) {
  if (s.size() < 3 || s.front() != '[') return false;
  const auto close = s.find(']');
  if (close == std::string_view::npos) return false;
  const std::string_view inside = s.substr(1, close - 1);
  if (inside == "*") {
    index = -1;
  } else {
    if (inside.empty() || inside.size() > 3) return false;
    index = 0;
    for (char c : inside) {
      if (c < '0' || c > '9') return false;
      index = index * 10 + (c - '0');
    }
  }
  s.remove_prefix(close + 1);
  return true;
}

}  // namespace

Parameter Parameter::resolve(const SceneSpec& scene, const std::string& key) {
  Parameter p;
  p.key_ = key;
  p.links_ = scene.model.links.size();
  std::string_view s = key;
  auto bad = [&](const std::string& why) -> Parameter { throw std::invalid_argument("`" + key + "` " + why + ": " + kHelp); };
  auto link_in_range = [&](int i) {
    if (i >= static_cast<int>(p.links_))
      throw std::invalid_argument("`" + key + "`: link index " + std::to_string(i) + " does not exist (the model has " +
                                  std::to_string(p.links_) + " link" + (p.links_ == 1 ? "" : "s") + ")");
  };
  if (s == "model.gravity") return p.field_ = Field::gravity, p;
  if (s == "model.omega") return p.field_ = Field::omega, p;
  if (s == "model.psi0") return p.field_ = Field::psi0, p;
  if (s.starts_with("model.link")) {
    s.remove_prefix(10);
    if (!take_index(s, p.link_) || !s.starts_with(".")) return bad("is not a key of one link");
    link_in_range(p.link_);
    s.remove_prefix(1);
    const std::pair<std::string_view, Field> fields[] = {
        {"mass", Field::mass},           {"length", Field::length},   {"com", Field::com},
        {"stiffness", Field::stiffness}, {"damping", Field::damping}, {"radius", Field::radius}};
    for (const auto& [name, f] : fields)
      if (s == name) return p.field_ = f, p;
    if (s.starts_with("inertia")) {
      s.remove_prefix(7);
      int j = 0;
      if (!take_index(s, j) || !s.empty() || j < 0 || j > 2) return bad("is not inertia[0], [1] or [2]");
      for (std::size_t i = 0; i < p.links_; ++i)
        if ((p.link_ < 0 || static_cast<int>(i) == p.link_) && scene.model.links[i].inertia_from_cylinder)
          throw std::invalid_argument("`" + key + "`: link " + std::to_string(i) +
                                      " has inertia = \"cylinder\", computed from mass, radius and length; sweep those");
      p.index_ = j;
      return p.field_ = Field::inertia, p;
    }
    return bad("is not a numeric key of a link");
  }
  if (s.starts_with("initial.")) {
    s.remove_prefix(8);
    const std::pair<std::string_view, Field> fields[] = {
        {"phi", Field::phi}, {"theta", Field::theta}, {"dphi", Field::dphi}, {"dtheta", Field::dtheta}};
    for (const auto& [name, f] : fields)
      if (s.starts_with(name) && s.size() > name.size() && s[name.size()] == '[') {
        s.remove_prefix(name.size());
        if (!take_index(s, p.link_) || !s.empty()) return bad("needs a link index, e.g. initial.phi[1]");
        link_in_range(p.link_);
        return p.field_ = f, p;
      }
    return bad("is not initial.phi[i], theta[i], dphi[i] or dtheta[i]");
  }
  return bad("cannot be set by a sweep or scan");
}

void Parameter::apply(ModelSpec& m, InitialSpec& initial, double v) const {
  switch (field_) {
    case Field::gravity: m.gravity = v; return;
    case Field::omega: m.omega = v; return;
    case Field::psi0: m.psi0 = v; return;
    default: break;
  }
  for (std::size_t i = 0; i < links_; ++i) {
    if (link_ >= 0 && static_cast<int>(i) != link_) continue;
    LinkSpec& l = m.links[i];
    switch (field_) {
      case Field::mass: l.mass = v; break;
      case Field::length: l.length = v; break;
      case Field::com: l.com = v; break;
      case Field::stiffness: l.stiffness = v; break;
      case Field::damping: l.damping = v; break;
      case Field::radius: l.radius = v; break;
      case Field::inertia: l.inertia[static_cast<std::size_t>(index_)] = v; break;
      case Field::phi: initial.phi[i] = v; break;
      case Field::theta: initial.theta[i] = v; break;
      case Field::dphi: initial.dphi[i] = v; break;
      case Field::dtheta: initial.dtheta[i] = v; break;
      default: break;
    }
    if (l.inertia_from_cylinder) l.inertia = cylinder_inertia(l.mass, l.radius, l.length);
  }
}

double Parameter::value_in(const ModelSpec& m, const InitialSpec& initial) const {
  const std::size_t i = link_ < 0 ? 0 : static_cast<std::size_t>(link_);
  switch (field_) {
    case Field::gravity: return m.gravity;
    case Field::omega: return m.omega;
    case Field::psi0: return m.psi0;
    case Field::mass: return m.links[i].mass;
    case Field::length: return m.links[i].length;
    case Field::com: return m.links[i].com;
    case Field::stiffness: return m.links[i].stiffness;
    case Field::damping: return m.links[i].damping;
    case Field::radius: return m.links[i].radius;
    case Field::inertia: return m.links[i].inertia[static_cast<std::size_t>(index_)];
    case Field::phi: return initial.phi[i];
    case Field::theta: return initial.theta[i];
    case Field::dphi: return initial.dphi[i];
    case Field::dtheta: return initial.dtheta[i];
  }
  return 0;
}

SceneSpec with_parameters(const SceneSpec& scene, const std::vector<Parameter>& parameters,
                          const std::vector<double>& values) {
  SceneSpec s = scene;
  for (std::size_t k = 0; k < parameters.size(); ++k) parameters[k].apply(s.model, s.initial, values.at(k));
  return s;
}

void check_parameter_key(const SceneSpec& scene, const std::string& key) {
  try {
    Parameter::resolve(scene, key);
  } catch (const std::invalid_argument& e) {
    // The keys of this scene that can be set, for a did-you-mean.
    std::vector<std::string> keys{"model.gravity", "model.omega", "model.psi0"};
    const std::size_t n = scene.model.links.size();
    for (const std::string i : {std::string("*"), std::string("0"), std::to_string(n - 1)}) {
      for (const char* f : {"mass", "length", "com", "stiffness", "damping", "radius"})
        keys.push_back("model.link[" + i + "]." + f);
      for (const char* f : {"phi", "theta", "dphi", "dtheta"}) keys.push_back(std::string("initial.") + f + "[" + i + "]");
    }
    const auto near = nearest_word(key, keys);
    throw std::invalid_argument(near ? "`" + key + "` is not a key a sweep or scan can set, did you mean `" + *near + "`?"
                                     : e.what());
  }
}

}  // namespace cardan
