#include "runner/model.h"

#include <cmath>
#include <map>
#include <set>
#include <numbers>

#include "core/constant_angle.h"
#include "core/ground_fixed.h"
#include "core/modified_universal_joint.h"
#include "core/revolute_joint.h"
#include "core/spherical_joint.h"

namespace talus::runner {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kUnitTol = 1e-9;  // an axis or Euler-parameter vector must be unit to this
constexpr double kBig = 1e6;       // generous upper bound for lengths (m), masses (kg), ...

json vec_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

}  // namespace

std::optional<Eigen::Vector3d> read_axis(ObjectReader& r, const std::string& key) {
  const json* v = r.get(key);
  if (v && v->is_object()) {
    ObjectReader a(r.doc(), *v, r.path(key), r.errors(), {"along", "tilt_deg"});
    auto along = a.string("along");
    const json* tilt = a.object("tilt_deg", false);
    if (!along) return std::nullopt;
    const int p = *along == "x" ? 0 : *along == "y" ? 1 : *along == "z" ? 2 : -1;
    if (p < 0) { a.error("along", "one of \"x\", \"y\", \"z\"", a.get("along")); return std::nullopt; }
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();
    axis(p) = 1.0;
    if (tilt) {
      const char* names[3] = {"x", "y", "z"};
      std::vector<std::string> others;
      for (int k = 0; k < 3; ++k) if (k != p) others.push_back(names[k]);
      ObjectReader t(r.doc(), *tilt, a.path("tilt_deg"), r.errors(), others);
      for (int k = 0; k < 3; ++k) {
        if (k == p) continue;
        // the axis's projection on the (along, k) plane makes this angle with `along` (Eqs. 5-8)
        if (auto deg = t.number(names[k], false, -89.0, 89.0)) axis(k) = std::tan(*deg * kDeg);
      }
    }
    return axis.normalized();
  }
  auto vec = r.vec3(key);
  if (!vec) return std::nullopt;
  if (std::abs(vec->norm() - 1.0) > kUnitTol) {
    r.error(key, "a unit vector (or {\"along\", \"tilt_deg\"})", v);
    return std::nullopt;
  }
  return *vec;
}

std::optional<Model> build_model(const io::JsonDoc& doc, const json& model, Errors& errors) {
  const size_t errors_before = errors.size();
  Model out;
  out.system = std::make_unique<core::System>();
  core::System& sys = *out.system;
  ObjectReader top(doc, model, Pointer(""), errors,
                   {"name", "description", "gravity_m_s2", "observe", "bodies", "joints", "forces"});
  if (!top.ok()) return std::nullopt;
  auto name = top.string("name");
  top.string("description", false);
  auto gravity = top.vec3("gravity_m_s2");
  json resolved = {{"name", name.value_or("")}, {"gravity_m_s2", vec_json(gravity.value_or(Eigen::Vector3d::Zero()))}};

  // bodies ------------------------------------------------------------------
  std::map<std::string, int> index;
  std::set<std::string> invalid_bodies;  // named, but with a bad field: references to them are not errors too
  std::vector<core::Body> bodies;
  json rbodies = json::array();
  if (const json* arr = top.array("bodies")) {
    if (arr->empty()) top.error("bodies", "at least one body", arr);
    for (size_t k = 0; k < arr->size(); ++k) {
      ObjectReader b(doc, (*arr)[k], top.path("bodies") / k, errors,
                     {"name", "mass_kg", "inertia_kg_m2", "position_m", "euler_parameters", "length_m",
                      "velocity_m_s", "angular_velocity_rad_s"});
      if (!b.ok()) continue;
      core::Body body;
      auto bname = b.string("name");
      auto mass = b.number("mass_kg", true, 0.0, kBig, true);
      auto inertia = b.vec3("inertia_kg_m2");
      if (inertia && (inertia->minCoeff() <= 0.0)) { b.error("inertia_kg_m2", "three positive principal moments", b.get("inertia_kg_m2")); inertia.reset(); }
      // principal moments of a real body: each at most the sum of the other two
      if (inertia) {
        const Eigen::Vector3d& I = *inertia;
        const double slack = 1e-9 * I.sum();
        if (I(0) > I(1) + I(2) + slack || I(1) > I(0) + I(2) + slack || I(2) > I(0) + I(1) + slack) {
          b.error("inertia_kg_m2", "principal moments that satisfy the triangle inequality (each <= the sum of the other two)", b.get("inertia_kg_m2"));
          inertia.reset();
        }
      }
      auto r0 = b.vec3("position_m");
      auto p0 = b.vec4("euler_parameters");
      if (p0 && std::abs(p0->norm() - 1.0) > kUnitTol) { b.error("euler_parameters", "unit Euler parameters", b.get("euler_parameters")); p0.reset(); }
      auto length = b.number("length_m", false, 0.0, kBig);
      auto v0 = b.vec3("velocity_m_s", false);
      auto w0 = b.vec3("angular_velocity_rad_s", false);
      if (bname && index.count(*bname)) { b.error("name", "a body name not used before", b.get("name")); bname.reset(); }
      if (bname && (!mass || !inertia || !r0 || !p0)) invalid_bodies.insert(*bname);  // reported once, here
      if (!bname || !mass || !inertia || !r0 || !p0) continue;
      body.name = *bname; body.mass = *mass; body.inertia = *inertia; body.r0 = *r0; body.p0 = *p0;
      if (v0) body.v0 = *v0;
      if (w0) body.w0 = *w0;
      index[body.name] = static_cast<int>(bodies.size());
      bodies.push_back(body);
      json rb = {{"name", body.name}, {"mass_kg", body.mass}, {"inertia_kg_m2", vec_json(body.inertia)},
                 {"position_m", vec_json(body.r0)},
                 {"euler_parameters", json::array({body.p0(0), body.p0(1), body.p0(2), body.p0(3)})}};
      if (length) rb["length_m"] = *length;
      rbodies.push_back(rb);
    }
  }
  for (const auto& b : bodies) sys.add_body(b);
  resolved["bodies"] = rbodies;

  auto body_ref = [&](ObjectReader& r, const std::string& key) -> std::optional<int> {
    auto n = r.string(key);
    if (!n) return std::nullopt;
    auto it = index.find(*n);
    if (it == index.end() && invalid_bodies.count(*n)) return std::nullopt;
    if (it == index.end()) {
      std::string known;
      for (const auto& [k, v] : index) known += (known.empty() ? "" : ", ") + k;
      r.error(key, "the name of a body (" + known + ")", r.get(key));
      return std::nullopt;
    }
    return it->second;
  };

  // joints ------------------------------------------------------------------
  json rjoints = json::array();
  if (const json* arr = top.array("joints")) {
    for (size_t k = 0; k < arr->size(); ++k) {
      const json& jv = (*arr)[k];
      const Pointer jp = top.path("joints") / k;
      std::string type = jv.is_object() && jv.contains("type") && jv["type"].is_string() ? jv["type"].get<std::string>() : "";
      std::vector<std::string> keys = {"name", "type", "frame"};
      if (type == "ground_fixed") keys.insert(keys.end(), {"body"});
      else if (type == "spherical") keys.insert(keys.end(), {"body_i", "body_j", "point_m"});
      else if (type == "revolute") keys.insert(keys.end(), {"body_i", "body_j", "point_m", "axis"});
      else if (type == "constant_angle") keys.insert(keys.end(), {"body_i", "body_j", "axis"});
      else if (type == "universal" || type == "modified_universal")
        keys.insert(keys.end(), {"body_i", "body_j", "point_j_m", "link_direction", "link_length_m", "axis_i", "axis_j"});
      ObjectReader j(doc, jv, jp, errors, keys);
      if (!j.ok()) continue;
      auto jname = j.string("name");
      auto jtype = j.string("type");
      if (!jtype) continue;
      if (keys.size() == 3) {
        j.error("type", "one of ground_fixed, spherical, revolute, constant_angle, universal, modified_universal", j.get("type"));
        continue;
      }
      const std::string frame = j.string("frame", false).value_or("global");
      if (frame != "global" && frame != "body") { j.error("frame", "\"global\" or \"body\"", j.get("frame")); continue; }
      const bool body_frame = frame == "body";
      json rj = {{"name", jname.value_or("")}, {"type", type}};
      std::unique_ptr<core::Constraint> c;
      if (type == "ground_fixed") {
        auto b = body_ref(j, "body");
        if (!b) continue;
        c = std::make_unique<core::GroundFixed>(*b, bodies[*b]);
        rj["body"] = bodies[*b].name;
      } else {
        auto bi = body_ref(j, "body_i");
        auto bj = body_ref(j, "body_j");
        if (bi && bj && *bi == *bj) { j.error("body_j", "a body other than body_i", j.get("body_j")); continue; }
        // points and axes given in a body frame are turned into global ones at the initial configuration
        auto gpoint = [&](const Eigen::Vector3d& p, int b) -> Eigen::Vector3d {
          return body_frame ? Eigen::Vector3d(bodies[b].r0 + core::rotation_from_euler(bodies[b].p0) * p) : p;
        };
        auto gaxis = [&](const Eigen::Vector3d& a, int b) -> Eigen::Vector3d {
          return body_frame ? Eigen::Vector3d(core::rotation_from_euler(bodies[b].p0) * a) : a;
        };
        if (type == "spherical" || type == "revolute") {
          auto P = j.vec3("point_m");
          std::optional<Eigen::Vector3d> axis;
          if (type == "revolute") axis = read_axis(j, "axis");
          if (!bi || !bj || !P || (type == "revolute" && !axis)) continue;
          const Eigen::Vector3d Pg = gpoint(*P, *bi);
          rj["body_i"] = bodies[*bi].name; rj["body_j"] = bodies[*bj].name; rj["point_m"] = vec_json(Pg);
          if (type == "spherical") {
            c = std::make_unique<core::SphericalJoint>(*bi, bodies[*bi], *bj, bodies[*bj], Pg);
          } else {
            const Eigen::Vector3d ag = gaxis(*axis, *bi);
            rj["axis"] = vec_json(ag);
            c = std::make_unique<core::RevoluteJoint>(*bi, bodies[*bi], *bj, bodies[*bj], Pg, ag);
          }
        } else if (type == "constant_angle") {
          auto axis = read_axis(j, "axis");
          if (!bi || !bj || !axis) continue;
          const Eigen::Vector3d ag = gaxis(*axis, *bi);
          rj["body_i"] = bodies[*bi].name; rj["body_j"] = bodies[*bj].name; rj["axis"] = vec_json(ag);
          c = std::make_unique<core::ConstantAngle>(*bi, bodies[*bi], *bj, bodies[*bj], ag);
        } else {  // universal, modified_universal
          auto Pj = j.vec3("point_j_m");
          auto si = read_axis(j, "axis_i");
          auto sj = read_axis(j, "axis_j");
          double l = j.number("link_length_m", false, 0.0, 1.0).value_or(0.0);
          Eigen::Vector3d dir(0, 0, -1);
          if (j.has("link_direction")) {
            if (auto d = read_axis(j, "link_direction")) dir = *d; else continue;
          } else if (l > 0.0) {
            j.error("link_direction", "a unit vector from P_j to P_i (link_length_m > 0)", nullptr);
            continue;
          }
          if (type == "universal" && l != 0.0) {
            j.error("link_length_m", "0 for a classical universal joint (use modified_universal for a link)", j.get("link_length_m"));
            continue;
          }
          if (!bi || !bj || !Pj || !si || !sj) continue;
          const Eigen::Vector3d Pjg = gpoint(*Pj, *bj);
          const Eigen::Vector3d Pig = Pjg + l * gaxis(dir, *bj);
          const Eigen::Vector3d sig = gaxis(*si, *bi), sjg = gaxis(*sj, *bj);
          rj["body_i"] = bodies[*bi].name; rj["body_j"] = bodies[*bj].name;
          rj["point_j_m"] = vec_json(Pjg); rj["point_i_m"] = vec_json(Pig);
          rj["axis_i"] = vec_json(sig); rj["axis_j"] = vec_json(sjg); rj["link_length_m"] = l;
          if (type == "universal") {
            auto u = std::make_unique<core::UniversalJoint>(*bi, bodies[*bi], *bj, bodies[*bj], Pjg, sig, sjg);
            out.axis_joints.push_back({jname.value_or(""), u->geometry()});
            c = std::move(u);
          } else {
            auto u = std::make_unique<core::ModifiedUniversalJoint>(*bi, bodies[*bi], *bj, bodies[*bj], Pjg, Pig, sig, sjg);
            out.axis_joints.push_back({jname.value_or(""), u->geometry()});
            c = std::move(u);
          }
        }
      }
      if (c) {
        c->name = jname.value_or("");
        sys.add_constraint(std::move(c));
        rjoints.push_back(rj);
      }
    }
  }
  resolved["joints"] = rjoints;

  // force elements ------------------------------------------------------------
  json rforces = json::array();
  if (const json* arr = top.array("forces")) {
    for (size_t k = 0; k < arr->size(); ++k) {
      const json& fv = (*arr)[k];
      std::string type = fv.is_object() && fv.contains("type") && fv["type"].is_string() ? fv["type"].get<std::string>() : "";
      std::vector<std::string> keys = {"name", "type", "enabled"};
      if (type == "rom_cone")
        keys.insert(keys.end(), {"reference_body", "moving_body", "frame_xi", "frame_eta", "u_r", "knots_deg",
                                 "interpolation", "delta_sigma_deg", "max_moment_N_m"});
      else if (type == "joint_damper") keys.insert(keys.end(), {"reference_body", "moving_body", "coefficient_N_m_s"});
      ObjectReader f(doc, fv, top.path("forces") / k, errors, keys);
      if (!f.ok()) continue;
      auto fname = f.string("name");
      auto ftype = f.string("type");
      const bool enabled = f.boolean("enabled", false).value_or(true);
      if (!ftype) continue;
      json rf = {{"name", fname.value_or("")}, {"type", type}, {"enabled", enabled}};
      if (type == "gravity") {
        if (!gravity) continue;
        std::vector<double> masses;
        for (const auto& b : bodies) masses.push_back(b.mass);
        if (enabled) {
          auto g = std::make_unique<core::Gravity>(*gravity, masses);
          g->name = fname.value_or("");
          out.gravity = g.get();
          sys.add_force(std::move(g));
        }
      } else if (type == "rom_cone") {
        auto mov = body_ref(f, "moving_body");
        auto ref = body_ref(f, "reference_body");
        auto uxi = read_axis(f, "frame_xi");
        auto ueta = read_axis(f, "frame_eta");
        auto ur = read_axis(f, "u_r");
        auto interp = f.string("interpolation", false).value_or("periodic_linear");
        if (interp != "periodic_linear") f.error("interpolation", "\"periodic_linear\"", f.get("interpolation"));
        auto ds = f.number("delta_sigma_deg", true, 0.0, 90.0, true);
        auto mp = f.number("max_moment_N_m", true, 0.0, kBig);
        std::vector<core::ConeKnot> knots;
        bool knots_ok = true;
        if (const json* ka = f.array("knots_deg")) {
          if (ka->empty()) { f.error("knots_deg", "at least one [longitude, sigma_max] knot", ka); knots_ok = false; }
          for (size_t q = 0; q < ka->size(); ++q) {
            const json& kn = (*ka)[q];
            const bool good = kn.is_array() && kn.size() == 2 && kn[0].is_number() && kn[1].is_number() &&
                              std::isfinite(kn[0].get<double>()) && kn[1].get<double>() > 0.0 &&
                              kn[1].get<double>() < 180.0 && kn[0].get<double>() >= 0.0 && kn[0].get<double>() < 360.0;
            if (!good) {
              errors.add(doc.where(f.path("knots_deg") / q) + ": expected [longitude in [0, 360), sigma_max in (0, 180)] in degrees, got " + describe(&kn));
              knots_ok = false;
              continue;
            }
            for (const auto& prev : knots)
              if (std::abs(prev.longitude - kn[0].get<double>() * kDeg) < 1e-12) {
                errors.add(doc.where(f.path("knots_deg") / q) + ": expected distinct longitudes, got a repeated one");
                knots_ok = false;
              }
            knots.push_back({kn[0].get<double>() * kDeg, kn[1].get<double>() * kDeg});
          }
        } else knots_ok = false;
        if (uxi && ueta && std::abs(uxi->dot(*ueta)) > kUnitTol) {
          f.error("frame_eta", "a unit vector perpendicular to frame_xi", f.get("frame_eta"));
          ueta.reset();
        }
        if (!mov || !ref || !uxi || !ueta || !ur || !ds || !mp || !knots_ok) continue;
        const core::Body &bm = bodies[*mov], &br = bodies[*ref];
        // frames given in global coordinates at the initial configuration
        const Eigen::Vector3d lxi = core::local_vector(br, *uxi), leta = core::local_vector(br, *ueta), lur = core::local_vector(bm, *ur);
        auto cone = std::make_unique<core::RomCone>(*mov, *ref, lxi, leta, lur, knots, *ds * kDeg, *mp, enabled);
        cone->name = fname.value_or("");
        if (!out.cone) out.cone = cone.get();
        json rk = json::array();
        for (const auto& kn : *f.get("knots_deg")) rk.push_back(kn);
        rf.update({{"moving_body", bm.name}, {"reference_body", br.name}, {"frame_xi", vec_json(*uxi)},
                   {"frame_eta", vec_json(*ueta)}, {"u_r", vec_json(*ur)}, {"knots_deg", rk},
                   {"interpolation", interp}, {"delta_sigma_deg", *ds}, {"max_moment_N_m", *mp}});
        sys.add_force(std::move(cone));
      } else if (type == "joint_damper") {
        auto mov = body_ref(f, "moving_body");
        auto ref = body_ref(f, "reference_body");
        auto c = f.number("coefficient_N_m_s", true, 0.0, kBig);
        if (!mov || !ref || !c) continue;
        rf.update({{"moving_body", bodies[*mov].name}, {"reference_body", bodies[*ref].name}, {"coefficient_N_m_s", *c}});
        if (enabled) {
          auto d = std::make_unique<core::JointDamper>(*mov, *ref, *c);
          d->name = fname.value_or("");
          out.damper = d.get();
          sys.add_force(std::move(d));
        }
      } else {
        f.error("type", "one of gravity, rom_cone, joint_damper", f.get("type"));
        continue;
      }
      rforces.push_back(rf);
    }
  }
  resolved["forces"] = rforces;

  if (auto obs = top.string("observe", false)) {
    auto it = index.find(*obs);
    if (it != index.end()) out.observe = it->second;
    else if (!invalid_bodies.count(*obs)) top.error("observe", "the name of a body", top.get("observe"));
  }
  resolved["observe"] = bodies.empty() ? "" : bodies[static_cast<size_t>(out.observe)].name;
  if (errors.size() != errors_before) return std::nullopt;

  // the assembled initial configuration must satisfy the constraints
  Eigen::VectorXd q, v, phi, gamma;
  Eigen::MatrixXd D;
  sys.initial_coordinates(q, v);
  core::State s;
  core::make_state(sys.nb(), q.data(), v.data(), 0.0, s);
  sys.assemble(s, phi, D, gamma);
  if (phi.size() && phi.norm() > 1e-9)
    errors.add(doc.where(Pointer("/joints")) + ": expected the initial configuration to satisfy the joints, got |Phi| = " + json(phi.norm()).dump());
  if (sys.nc() > sys.nv())
    errors.add(doc.where(Pointer("/joints")) + ": expected at most " + std::to_string(sys.nv()) + " constraint equations, got " + std::to_string(sys.nc()));
  if (errors.size() != errors_before) return std::nullopt;
  resolved["degrees_of_freedom"] = sys.nv() - sys.nc();
  out.resolved = std::move(resolved);
  return out;
}

}  // namespace talus::runner
