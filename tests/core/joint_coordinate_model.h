// An independent formulation of the foot-and-leg model (docs/equations.md) in joint coordinates, used as
// the reference for the Cartesian engine (tests/core/joint_coordinates_test.cpp,
// bench/accuracy_bench.cpp). Written from scratch: it uses none of core/ and none of runner/.
//
//   leg fixed; the talus (massless) turns by θ1 about the talocrural axis s_j through P_j (fixed
//   in the leg); the main foot and the toes, locked together, turn by θ2 about the talocalcaneal
//   axis s_i through P_i = P_j + d (s_i and d fixed in the talus; d = 0: classical joint).
//   R1 = Rot(s_j, θ1), R = R1 Rot(s_i0, θ2), ω = θ̇1 s_j + θ̇2 s_i, s_i = R1 s_i0, d = R1 d0.
//   Centre of mass of body k: c_k = P_j + d + ρ_k, ρ_k = R (c_k0 - P_i0).
//   Partial velocities: v_k1 = s_j × (d + ρ_k), v_k2 = s_i × ρ_k; partial angular velocities s_j, s_i.
//   Velocity-product terms (exact): α_vp = θ̇1 θ̇2 s_j × s_i,
//     a_k,vp = θ̇1² s_j × (s_j × d) + α_vp × ρ_k + ω × (ω × ρ_k).
//   Kane: Σ_k v_kr·(m_k g - m_k c̈_k) + ω_r·(T - J ω̇ - ω × J ω) = 0 (r = 1, 2) gives M(θ) θ̈ = Q(θ, θ̇)
//   with M_rs = Σ_k m_k v_kr·v_ks + ω_r·J ω_s, J = Σ_k R J'_k Rᵀ, T the cone and damper moments.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Dense>

namespace talus::jc {

using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;
using Y = Eigen::Vector4d;  // (θ1, θ2, θ̇1, θ̇2)

inline constexpr double kDeg = std::numbers::pi / 180.0;

inline M3 cross_matrix(const V3& a) {
  M3 m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

// rotation by angle t about the unit axis u (Rodrigues)
inline M3 axis_rotation(const V3& u, double t) {
  const M3 K = cross_matrix(u);
  return M3::Identity() + std::sin(t) * K + (1.0 - std::cos(t)) * K * K;
}

// axes as tilts (docs/equations.md, the paper's Eqs. 5-8): ρ = 19.8°, θ = 35.3°, ε = 6.0°, τ = 8.0°
inline V3 talocalcaneal_axis() {
  const double rho = 19.8 * kDeg, theta = 35.3 * kDeg;
  const double th_re = std::atan(std::tan(theta) * std::cos(rho));
  return V3(std::cos(rho) * std::cos(th_re), std::sin(rho) * std::cos(th_re), std::sin(th_re));
}
inline V3 talocrural_axis() {
  const double eps = 6.0 * kDeg, tau = 8.0 * kDeg;
  const double tau_re = std::atan(std::tan(tau) * std::cos(eps));
  return V3(std::sin(eps) * std::cos(tau_re), std::cos(eps) * std::cos(tau_re), std::sin(tau_re));
}

struct RigidPart {
  double mass;
  V3 inertia;  // principal moments, axes along the global axes at θ = 0
  V3 com0;     // centre of mass at θ = 0
};

struct Options {
  double link_length = 0.0;  // l; P_i = P_j + (0, 0, -l)
  bool cone = false;         // range-of-motion cone (docs/equations.md)
  bool damper = false;       // joint damper (docs/equations.md), j_h = 0.568 N·m·s
};

class FootModel {
 public:
  explicit FootModel(const Options& o)
      : opt_(o),
        sj_(talocrural_axis()),
        si0_(talocalcaneal_axis()),
        Pj_(0.0544, 0.0, 0.1080),
        d0_(0.0, 0.0, -o.link_length),
        Pi0_(Pj_ + d0_),
        parts_{{{0.2051, V3(0.0001003, 0.0001003, 0.0002006), V3(0.2177, 0.0, 0.0367)},    // toes
                {1.2000, V3(0.0013818, 0.0038337, 0.0037110), V3(0.0907, 0.0, 0.0562)}}} {}  // main foot

  static constexpr int kMainFoot = 1;
  const V3& s_j() const { return sj_; }
  const V3& s_i0() const { return si0_; }

  // the pose at θ: talus rotation, foot rotation, s_i, d
  struct Pose {
    M3 R1, R;
    V3 si, d;
  };
  Pose pose(double th1, double th2) const {
    Pose p;
    p.R1 = axis_rotation(sj_, th1);
    p.R = p.R1 * axis_rotation(si0_, th2);
    p.si = p.R1 * si0_;
    p.d = p.R1 * d0_;
    return p;
  }

  V3 com(const Y& y, int part = kMainFoot) const {
    const Pose p = pose(y(0), y(1));
    return Pj_ + p.d + p.R * (parts_[part].com0 - Pi0_);
  }
  V3 com_velocity(const Y& y, int part = kMainFoot) const {
    const Pose p = pose(y(0), y(1));
    const V3 rho = p.R * (parts_[part].com0 - Pi0_);
    return y(2) * sj_.cross(p.d + rho) + y(3) * p.si.cross(rho);
  }
  V3 foot_angular_velocity(const Y& y) const { return y(2) * sj_ + y(3) * pose(y(0), y(1)).si; }

  // kinetic + gravitational energy (gravity (0, 0, -9.81), zero at z = 0)
  double energy(const Y& y) const {
    const Pose p = pose(y(0), y(1));
    const V3 w = y(2) * sj_ + y(3) * p.si;
    double e = 0.0;
    for (const auto& b : parts_) {
      const V3 rho = p.R * (b.com0 - Pi0_);
      const V3 c = Pj_ + p.d + rho;
      const V3 v = y(2) * sj_.cross(p.d + rho) + y(3) * p.si.cross(rho);
      const M3 J = p.R * b.inertia.asDiagonal() * p.R.transpose();
      e += 0.5 * b.mass * v.squaredNorm() + 0.5 * w.dot(J * w) - b.mass * g_.dot(c);
    }
    return e;
  }

  // the cone's angles (docs/equations.md) of the main foot's u_r = R (1, 0, 0) in the leg's joint frame
  struct ConeAngles {
    double psi, sigma, sigma_max, kappa;
    V3 u_r, n;  // n: the cone's inward normal at (ψ, σ_max)
  };
  static ConeAngles cone_angles(const M3& R) {
    const V3 u_xi(0.0, 0.0, -1.0), u_eta(0.0, 1.0, 0.0);
    const V3 u_zeta = u_xi.cross(u_eta);
    ConeAngles a;
    a.u_r = R * V3(1.0, 0.0, 0.0);
    a.psi = std::atan2(a.u_r.dot(u_eta), a.u_r.dot(u_xi));
    if (a.psi < 0.0) a.psi += 2.0 * std::numbers::pi;
    a.sigma = std::acos(std::clamp(a.u_r.dot(u_zeta), -1.0, 1.0));
    a.sigma_max = sigma_max(a.psi);
    a.kappa = a.sigma - a.sigma_max;
    const double cs = std::cos(a.sigma_max), ss = std::sin(a.sigma_max);
    a.n = -(cs * std::cos(a.psi) * u_xi + cs * std::sin(a.psi) * u_eta - ss * u_zeta);
    return a;
  }
  ConeAngles cone_angles(const Y& y) const { return cone_angles(pose(y(0), y(1)).R); }

  // cone + damper moment on the main foot (the leg is fixed, so ω_leg = 0)
  V3 applied_moment(const M3& R, const V3& w) const {
    V3 m = V3::Zero();
    if (opt_.damper) m -= 0.5680 * w;
    if (opt_.cone) {
      const ConeAngles a = cone_angles(R);
      const double r = a.kappa / (11.5 * kDeg);
      if (r > 0.0) m += 226.0 * (r >= 1.0 ? 1.0 : r * r * (3.0 - 2.0 * r)) * a.u_r.cross(a.n);
    }
    return m;
  }
  // periodic piecewise-linear σ_max through (0°, 35°), (90°, 35°), (180°, 20°), (270°, 25°)
  static double sigma_max(double psi) {
    static constexpr std::array<double, 5> lon = {0.0, 90.0, 180.0, 270.0, 360.0};
    static constexpr std::array<double, 5> val = {35.0, 35.0, 20.0, 25.0, 35.0};
    const double a = std::fmod(psi / kDeg, 360.0);
    int k = std::min(3, static_cast<int>(a / 90.0));
    const double f = (a - lon[k]) / (lon[k + 1] - lon[k]);
    return ((1.0 - f) * val[k] + f * val[k + 1]) * kDeg;
  }

  // ẏ = (θ̇, θ̈) from M(θ) θ̈ = Q(θ, θ̇)
  Y rate(const Y& y) const {
    const double w1 = y(2), w2 = y(3);
    const Pose p = pose(y(0), y(1));
    const V3 w = w1 * sj_ + w2 * p.si;
    const V3 alpha_vp = w1 * w2 * sj_.cross(p.si);
    const V3 aP_vp = w1 * w1 * sj_.cross(sj_.cross(p.d));
    Eigen::Matrix2d M = Eigen::Matrix2d::Zero();
    Eigen::Vector2d Q = Eigen::Vector2d::Zero();
    M3 J = M3::Zero();
    for (const auto& b : parts_) {
      const V3 rho = p.R * (b.com0 - Pi0_);
      const V3 v[2] = {sj_.cross(p.d + rho), p.si.cross(rho)};
      const V3 a_vp = aP_vp + alpha_vp.cross(rho) + w.cross(w.cross(rho));
      const V3 f = b.mass * (g_ - a_vp);
      for (int r = 0; r < 2; ++r) {
        for (int s = 0; s < 2; ++s) M(r, s) += b.mass * v[r].dot(v[s]);
        Q(r) += v[r].dot(f);
      }
      J += p.R * b.inertia.asDiagonal() * p.R.transpose();
    }
    const V3 om[2] = {sj_, p.si};
    const V3 torque = applied_moment(p.R, w) - J * alpha_vp - w.cross(J * w);
    for (int r = 0; r < 2; ++r) {
      for (int s = 0; s < 2; ++s) M(r, s) += om[r].dot(J * om[s]);
      Q(r) += om[r].dot(torque);
    }
    const Eigen::Vector2d acc = M.llt().solve(Q);
    return Y(w1, w2, acc(0), acc(1));
  }

 private:
  Options opt_;
  V3 sj_, si0_, Pj_, d0_, Pi0_;
  V3 g_{0.0, 0.0, -9.81};
  std::array<RigidPart, 2> parts_;
};

inline Y rk4_step(const FootModel& m, const Y& y, double h) {
  const Y k1 = m.rate(y);
  const Y k2 = m.rate(y + 0.5 * h * k1);
  const Y k3 = m.rate(y + 0.5 * h * k2);
  const Y k4 = m.rate(y + h * k3);
  return y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// the state at t_k = k·out_step, k = 0..n_out, from rest at θ = 0
struct Trajectory {
  std::vector<Y> y;
  long steps = 0;  // integration steps taken (accepted)
  long rejected = 0;
};

// classical RK4 with a fixed step out_step / substeps
inline Trajectory integrate_rk4(const FootModel& m, double out_step, long n_out, int substeps) {
  Trajectory tr;
  Y y = Y::Zero();
  tr.y.push_back(y);
  const double h = out_step / substeps;
  for (long k = 0; k < n_out; ++k) {
    for (int s = 0; s < substeps; ++s) y = rk4_step(m, y, h);
    tr.steps += substeps;
    tr.y.push_back(y);
  }
  return tr;
}

// adaptive RK4 with step doubling: a step h is compared with two steps h/2; the difference/15
// estimates the error of the two half steps, which are accepted with Richardson's correction
// (5th order) when max_i |err_i| / (tol (1 + |y_i|)) ≤ 1. Steps end exactly on the output instants.
inline Trajectory integrate_adaptive(const FootModel& m, double out_step, long n_out, double tol) {
  Trajectory tr;
  Y y = Y::Zero();
  tr.y.push_back(y);
  double h = 1e-4;
  const double h_max = out_step;
  for (long k = 0; k < n_out; ++k) {
    double t = k * out_step;
    const double t_end = (k + 1) * out_step;
    while (t < t_end) {
      const bool last = t + h >= t_end - 1e-15;
      const double hs = last ? t_end - t : h;
      const Y big = rk4_step(m, y, hs);
      const Y half = rk4_step(m, rk4_step(m, y, 0.5 * hs), 0.5 * hs);
      const Y err = (half - big) / 15.0;
      double e = 0.0;
      for (int i = 0; i < 4; ++i) e = std::max(e, std::abs(err(i)) / (tol * (1.0 + std::abs(half(i)))));
      if (e <= 1.0) {
        y = half + err;
        t = last ? t_end : t + hs;
        ++tr.steps;
      } else {
        ++tr.rejected;
      }
      const double fac = e > 0.0 ? 0.9 * std::pow(e, -0.2) : 4.0;
      const double h_new = hs * std::clamp(fac, 0.1, 4.0);
      // a step cut short to land on t_end says nothing against the longer step
      h = std::min(h_max, last && e <= 1.0 ? std::max(h, h_new) : h_new);
    }
    tr.y.push_back(y);
  }
  return tr;
}

}  // namespace talus::jc
