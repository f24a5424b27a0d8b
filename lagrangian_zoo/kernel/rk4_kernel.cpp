// Compiled RK4 kernel of lagrangian-zoo: the fixed-step Runge-Kutta-Munthe-Kaas integrator of
// lagrangian_zoo/simulate.py (and batch.py): ABA + viscous + regularised Coulomb joint friction,
// force elements, rolling constraints (KKT by the range-space method) and prescribed coordinates,
// described by data from Python (lagrangian_zoo/kernel/elements.py), inputs held over each call,
// with no Python in the per-step loop.
//
// Why it exists: the Python loop costs ~10 us per RK4 stage in interpreter and numpy overhead,
// ~40x Pinocchio's own ABA for a 3-dof arm (issue 12). Pinocchio's C++ algorithms are the same
// ones the Python bindings call (aba, integrate, dIntegrate, energies); this file only loops.
//
// C ABI (called through ctypes; no binding library needed). The model is rebuilt here from a
// flat description of the Python pin.Model (joint kinds, placements, inertias, gravity, armature),
// and lagrangian_zoo/kernel/__init__.py checks that its ABA equals the Python model's to round-off
// before any use.
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/energy.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/spatial.hpp>
#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

using namespace pinocchio;
typedef Eigen::VectorXd Vec;
typedef Eigen::Map<const Vec> CMap;

enum Kind {
  K_RX = 0, K_RY, K_RZ, K_R_AXIS, K_RUBX, K_RUBY, K_RUBZ, K_RUB_AXIS, K_PX, K_PY, K_PZ, K_P_AXIS,
  K_FREEFLYER, K_PLANAR, K_SPHERICAL, K_SPHERICAL_ZYX, K_TRANSLATION
};

struct Kernel {
  Model model;
  bool chart_jac = false;
  // a pool of Pinocchio workspaces: a Data of a 37-dof model costs ~1 ms to allocate, more than a
  // short call's work (a zero-order-hold segment of two steps, one adaptive-integrator evaluation)
  std::mutex mu;
  std::vector<std::unique_ptr<Data>> pool;
  std::unique_ptr<Data> take() {
    std::lock_guard<std::mutex> g(mu);
    if (pool.empty()) return std::unique_ptr<Data>(new Data(model));
    std::unique_ptr<Data> p = std::move(pool.back());
    pool.pop_back();
    return p;
  }
  void give(std::unique_ptr<Data> p) {
    std::lock_guard<std::mutex> g(mu);
    pool.push_back(std::move(p));
  }
};

static void set_err(char *err, int errlen, const std::string &msg) {
  if (err && errlen > 0) {
    std::strncpy(err, msg.c_str(), errlen - 1);
    err[errlen - 1] = 0;
  }
}

static JointIndex add_joint(Model &m, int parent, int kind, const Eigen::Vector3d &axis, const SE3 &M,
                            const std::string &name) {
  switch (kind) {
  case K_RX: return m.addJoint(parent, JointModelRX(), M, name);
  case K_RY: return m.addJoint(parent, JointModelRY(), M, name);
  case K_RZ: return m.addJoint(parent, JointModelRZ(), M, name);
  case K_R_AXIS: return m.addJoint(parent, JointModelRevoluteUnaligned(axis), M, name);
  case K_RUBX: return m.addJoint(parent, JointModelRUBX(), M, name);
  case K_RUBY: return m.addJoint(parent, JointModelRUBY(), M, name);
  case K_RUBZ: return m.addJoint(parent, JointModelRUBZ(), M, name);
  case K_RUB_AXIS: return m.addJoint(parent, JointModelRevoluteUnboundedUnaligned(axis), M, name);
  case K_PX: return m.addJoint(parent, JointModelPX(), M, name);
  case K_PY: return m.addJoint(parent, JointModelPY(), M, name);
  case K_PZ: return m.addJoint(parent, JointModelPZ(), M, name);
  case K_P_AXIS: return m.addJoint(parent, JointModelPrismaticUnaligned(axis), M, name);
  case K_FREEFLYER: return m.addJoint(parent, JointModelFreeFlyer(), M, name);
  case K_PLANAR: return m.addJoint(parent, JointModelPlanar(), M, name);
  case K_SPHERICAL: return m.addJoint(parent, JointModelSpherical(), M, name);
  case K_SPHERICAL_ZYX: return m.addJoint(parent, JointModelSphericalZYX(), M, name);
  case K_TRANSLATION: return m.addJoint(parent, JointModelTranslation(), M, name);
  }
  return 0;
}

// ---------------------------------------------------------------------------------------------
// Plant components described by data (lagrangian_zoo/kernel/elements.py builds the description).
// An item is (kind, its integer parameters, its double parameters). The integers are structure
// (indices), shared by all rows of a batch; the doubles (coefficients, frame placements) may differ
// per row. Integer layout: [n_items, then per item: kind, n_int, n_dbl, int_0 .. int_{n_int-1}];
// each item's doubles follow the previous item's in the row's parameter vector.
// Adding a kind: one function below (force into f, non-conservative power into p_nc, stored
// energy returned) and one description in elements.py.
// ---------------------------------------------------------------------------------------------
enum ItemKind {
  E_JOINT_SPRING = 1, E_SPRING_DAMPER = 2, E_END_STOP = 3, E_BUSHING = 4, E_GROUND_CONTACT = 5,
  E_WHEEL_RAIL = 6, E_JOINT_PULSE = 7, E_FRAME_PUSH = 8, E_RELATIVE_FRICTION = 9, C_ROLLING_WHEEL = 101, P_PRESCRIBED = 201
};

struct Item {
  int kind;
  const int *I;
  int nI;
  int doff;
  int nD;
  std::vector<int> cols;   // velocity indices where the item's frame Jacobians can be nonzero
};

// the velocity indices of the joints supporting joint j (its Jacobian's possibly nonzero columns)
static void support_columns(const Model &m, int j, std::vector<int> &cols) {
  for (JointIndex s : m.supports[j])
    if (s > 0)
      for (int c = 0; c < m.joints[s].nv(); ++c) cols.push_back(m.joints[s].idx_v() + c);
}

struct Plan {
  std::vector<Item> els, cons;
  bool pm = false;
  int pm_nq = 0, pm_nv = 0;
  std::vector<int> pm_iq, pm_iv, pm_free;
  int ndbl = 0;
};

static bool parse_plan(const Model &m, const int *ints, int nints, int nv, Plan &plan, std::string &err) {
  if (!ints || nints == 0) return true;
  int n = ints[0], pos = 1, doff = 0;
  for (int i = 0; i < n; ++i) {
    if (pos + 3 > nints) { err = "truncated item table"; return false; }
    Item it{ints[pos], ints + pos + 3, ints[pos + 1], doff, ints[pos + 2]};
    pos += 3 + it.nI;
    doff += it.nD;
    if (pos > nints) { err = "truncated item table"; return false; }
    if (it.kind == E_BUSHING || it.kind == E_WHEEL_RAIL) {   // frame elements evaluated on their columns
      for (int f = 0; f < (it.kind == E_BUSHING ? 2 : 1); ++f) {
        if (it.I[f] < 0 || it.I[f] >= m.njoints) { err = "joint index out of range"; return false; }
        support_columns(m, it.I[f], it.cols);
      }
      std::sort(it.cols.begin(), it.cols.end());
      it.cols.erase(std::unique(it.cols.begin(), it.cols.end()), it.cols.end());
    }
    if (it.kind >= E_JOINT_SPRING && it.kind <= E_RELATIVE_FRICTION) plan.els.push_back(it);
    else if (it.kind == C_ROLLING_WHEEL) plan.cons.push_back(it);
    else if (it.kind == P_PRESCRIBED) {
      plan.pm = true;
      plan.pm_nq = it.I[0];
      plan.pm_nv = it.I[1];
      plan.pm_iq.assign(it.I + 2, it.I + 2 + plan.pm_nq);
      plan.pm_iv.assign(it.I + 2 + plan.pm_nq, it.I + 2 + plan.pm_nq + plan.pm_nv);
      std::vector<char> is_b(nv, 0);
      for (int j : plan.pm_iv) is_b[j] = 1;
      for (int j = 0; j < nv; ++j)
        if (!is_b[j]) plan.pm_free.push_back(j);
    } else { err = "unknown item kind " + std::to_string(it.kind); return false; }
  }
  plan.ndbl = doff;
  return true;
}

typedef Eigen::Matrix<double, 6, Eigen::Dynamic> Mat6x;

// per-thread scratch of the right-hand side
struct Scratch {
  Mat6x Ja, Jb, Ca, Cb;                        // full Jacobians; their support columns, compacted
  Eigen::Matrix<double, 3, Eigen::Dynamic> R3, T3, W3;
  Vec vc, fc, gc;
  Eigen::MatrixXd M, A, Ar, K;
  Vec h, drift, driftr, fel, tmp;
  void init(int nv) {
    Ja = Mat6x::Zero(6, nv);
    Jb = Mat6x::Zero(6, nv);
    Ca = Mat6x::Zero(6, nv);
    Cb = Mat6x::Zero(6, nv);
    R3.resize(3, nv);
    T3.resize(3, nv);
    W3.resize(3, nv);
    vc.resize(nv);
    fc.resize(nv);
    gc.resize(nv);
    fel.resize(nv);
    tmp.resize(nv);
    M.resize(nv, nv);
    h.resize(nv);
  }
};

// placement (rotation row-major, translation) of a frame in its parent joint, from 12 doubles
static SE3 placement_of(const double *P) {
  Eigen::Matrix3d R;
  R << P[0], P[1], P[2], P[3], P[4], P[5], P[6], P[7], P[8];
  return SE3(R, Eigen::Vector3d(P[9], P[10], P[11]));
}

// world placement and world-aligned Jacobian (6 x nv: linear, angular) of a frame at its origin;
// needs computeJointJacobians at the current q
static SE3 frame_kin(const Model &m, Data &d, int joint, const double *P, Mat6x &J) {
  SE3 pl = placement_of(P);
  J.setZero();
  getFrameJacobian(m, d, (JointIndex)joint, pl, LOCAL_WORLD_ALIGNED, J);
  return d.oMi[joint] * pl;
}

// joint spring: ints (iq, iv, is_angle); doubles (k, c, theta0)
static double el_joint_spring(const Item &it, const double *P, const Vec &q, const Vec &v, Vec &f, double &p_nc) {
  const int iq = it.I[0], iv = it.I[1];
  const double k = P[0], c = P[1], th0 = P[2];
  double dfl;
  if (it.I[2]) {
    const double cq = q[iq], sq = q[iq + 1], c0 = std::cos(th0), s0 = std::sin(th0);
    dfl = std::atan2(sq * c0 - cq * s0, cq * c0 + sq * s0);
  } else {
    dfl = q[iq] - th0;
  }
  const double damper = -c * v[iv];
  f[iv] += -k * dfl + damper;
  p_nc += damper * v[iv];
  return 0.5 * k * dfl * dfl;
}

// spring-damper between two frames' origins: ints (joint_a, joint_b); doubles (k, c, l0, P_a[12], P_b[12])
static double el_spring_damper(const Model &m, Data &d, const Item &it, const double *P, const Vec &v, Vec &f,
                               double &p_nc, Scratch &s) {
  const double k = P[0], c = P[1], l0 = P[2];
  SE3 Ma = frame_kin(m, d, it.I[0], P + 3, s.Ja);
  SE3 Mb = frame_kin(m, d, it.I[1], P + 15, s.Jb);
  Eigen::Vector3d dd = Mb.translation() - Ma.translation();
  const double L = dd.norm();
  Eigen::Vector3d u = L > 0 ? Eigen::Vector3d(dd / L) : Eigen::Vector3d::Zero();
  Eigen::MatrixXd J = s.Jb.topRows<3>() - s.Ja.topRows<3>();
  const double spring = k * (L - l0);
  const double damper = c * u.dot(J * v);
  Vec fs = -J.transpose() * (spring * u), fd = -J.transpose() * (damper * u);
  f += fs + fd;
  p_nc += fd.dot(v);
  return 0.5 * k * (L - l0) * (L - l0);
}

// unilateral end stops of one joint: ints (iq, iv); doubles (k, c, lower, upper)
static double el_end_stop(const Item &it, const double *P, const Vec &q, const Vec &v, Vec &f, double &p_nc) {
  const int iq = it.I[0], iv = it.I[1];
  const double k = P[0], c = P[1], lo = P[2], hi = P[3];
  const double x = q[iq];
  const double pen = std::max(lo - x, 0.0) - std::max(x - hi, 0.0);
  double tot = 0.0, cons = 0.0;
  if (pen > 0) {
    cons = k * pen;
    tot = std::max(k * pen - c * v[iv], 0.0);
  } else if (pen < 0) {
    cons = k * pen;
    tot = -std::max(-k * pen + c * v[iv], 0.0);
  }
  f[iv] += tot;
  p_nc += (tot - cons) * v[iv];
  return 0.5 * k * pen * pen;
}

// 3-D bushing between two frames: ints (joint_a, joint_b, rotational); doubles
// (K[3], C[3], K_rot[3], C_rot[3], P_a[12], P_b[12]); the law of forces.Bushing
static double el_bushing(const Model &m, Data &d, const Item &it, const double *P, const Vec &v, Vec &f,
                         double &p_nc, Scratch &s) {
  Eigen::Map<const Eigen::Vector3d> K(P), C(P + 3), Kr(P + 6), Cr(P + 9);
  SE3 Ma = frame_kin(m, d, it.I[0], P + 12, s.Ja);
  SE3 Mb = frame_kin(m, d, it.I[1], P + 24, s.Jb);
  // on the columns of the joints supporting a or b only (the others are zero): a 37-dof vehicle's
  // bushing touches 8 of them
  const int k = (int)it.cols.size();
  auto Jac = s.Ca.leftCols(k);
  auto Jbc = s.Cb.leftCols(k);
  auto vc = s.vc.head(k);
  for (int j = 0; j < k; ++j) {
    Jac.col(j) = s.Ja.col(it.cols[j]);
    Jbc.col(j) = s.Jb.col(it.cols[j]);
    vc[j] = v[it.cols[j]];
  }
  const Eigen::Matrix3d &Ra = Ma.rotation();
  Eigen::Vector3d dd = Mb.translation() - Ma.translation();
  // relative velocity of b's origin against a's material point there: v_b - (v_a + w_a x d)
  auto Jrel = s.R3.leftCols(k);
  Jrel = Jbc.topRows<3>() - Jac.topRows<3>();
  for (int j = 0; j < k; ++j) Jrel.col(j) -= Jac.col(j).tail<3>().cross(dd);
  auto Jt = s.T3.leftCols(k);
  Jt.noalias() = Ra.transpose() * Jrel;
  Eigen::Vector3d delta = Ra.transpose() * dd, ddelta = Jt * vc;
  auto fs = s.fc.head(k);
  auto fd = s.gc.head(k);
  fs.noalias() = -Jt.transpose() * K.cwiseProduct(delta);
  fd.noalias() = -Jt.transpose() * C.cwiseProduct(ddelta);
  double V = 0.5 * delta.dot(K.cwiseProduct(delta));
  if (it.I[2]) {
    Eigen::Matrix3d Rrel = Ra.transpose() * Mb.rotation();
    Eigen::Matrix3d Jl;
    Jlog3(Rrel, Jl);
    Eigen::Vector3d r = log3(Rrel);
    auto Jr = s.W3.leftCols(k);
    Jr.noalias() = Jl * (Mb.rotation().transpose() * (Jbc.bottomRows<3>() - Jac.bottomRows<3>()));
    Eigen::Vector3d dr = Jr * vc;
    fs.noalias() -= Jr.transpose() * Kr.cwiseProduct(r);
    fd.noalias() -= Jr.transpose() * Cr.cwiseProduct(dr);
    V += 0.5 * r.dot(Kr.cwiseProduct(r));
  }
  for (int j = 0; j < k; ++j) f[it.cols[j]] += fs[j] + fd[j];
  p_nc += fd.dot(vc);
  return V;
}

// compliant point contact with the ground plane z = height: ints (joint); doubles
// (k, c, mu, v_eps, height, d_c, P[12]); the law of forces.GroundContact
static double el_ground_contact(const Model &m, Data &d, const Item &it, const double *P, const Vec &v, Vec &f,
                                double &p_nc, Scratch &s) {
  const double k = P[0], c = P[1], mu = P[2], veps = P[3], height = P[4], dc = P[5];
  SE3 Mf = frame_kin(m, d, it.I[0], P + 6, s.Ja);
  const double depth = height - Mf.translation()[2];
  if (depth <= 0.0) return 0.0;
  Eigen::Vector3d vel = s.Ja.topRows<3>() * v;
  const double fn = std::max(0.0, k * depth - c * std::min(1.0, depth / dc) * vel[2]);
  const double scale = -mu * fn / std::sqrt(vel[0] * vel[0] + vel[1] * vel[1] + veps * veps);
  Eigen::Vector3d F(scale * vel[0], scale * vel[1], fn), Fnc(F[0], F[1], fn - k * depth);
  f += s.Ja.topRows<3>().transpose() * F;
  p_nc += Fnc.dot(vel);
  return 0.5 * k * depth * depth;
}

// rail height under a wheel: profile 0 flat, 1 raised cosine (h, L, X0) (rail_vehicle.RaisedCosine)
static double rail_height(int profile, const double *T, double X) {
  if (profile == 1) {
    const double sx = (X - T[2]) / T[1];
    return (0.0 <= sx && sx <= 1.0) ? 0.5 * T[0] * (1 - std::cos(2 * M_PI * sx)) : 0.0;
  }
  return 0.0;
}

// wheel-rail contact (linearised Hertz normal spring, Kalker linear creep): ints (joint, profile);
// doubles (side, y_nominal, kc, f11, f22, speed, conicity, r0, profile h, L, X0, P[12]);
// the law of mechanisms/rail_vehicle.WheelRailContact. On a flat rail the normal spring stores
// energy; on a profile the rail does work and the whole force is external.
static double el_wheel_rail(const Model &m, Data &d, const Item &it, const double *P, const Vec &v, double t, Vec &f,
                            double &p_nc, Scratch &s) {
  const double side = P[0], ynom = P[1], kc = P[2], f11 = P[3], f22 = P[4], speed = P[5], lam = P[6], r0 = P[7];
  const int profile = it.I[1];
  SE3 Mf = frame_kin(m, d, it.I[0], P + 11, s.Ja);
  const int k = (int)it.cols.size();          // the support columns of the wheelset's joint
  auto J = s.R3.leftCols(k);
  auto vc = s.vc.head(k);
  for (int j = 0; j < k; ++j) {
    J.col(j) = s.Ja.col(it.cols[j]).head<3>();
    vc[j] = v[it.cols[j]];
  }
  const Eigen::Vector3d &p = Mf.translation();
  const double zr = profile ? rail_height(profile, P + 8, p[0] + speed * t) : 0.0;
  Eigen::Vector3d F(0.0, 0.0, kc * (zr - p[2]));
  Eigen::Vector3d vel = J * vc;
  if (speed > 0) {
    const double r = r0 + side * lam * (p[1] - ynom);
    Eigen::Vector3d slip = vel - speed * (r / r0) * Mf.rotation().col(0);
    slip[0] += speed;
    F[0] = -f11 * slip[0] / speed;
    F[1] = -f22 * slip[1] / speed;
  }
  auto g = s.fc.head(k);
  g.noalias() = J.transpose() * F;
  for (int j = 0; j < k; ++j) f[it.cols[j]] += g[j];
  if (profile) {
    p_nc += F.dot(vel);
    return 0.0;
  }
  p_nc += F[0] * vel[0] + F[1] * vel[1];
  return 0.5 * kc * p[2] * p[2];
}

// a timed generalised force on one velocity (control/disturbance.JointTorquePulse): ints (iv);
// doubles (torque, start, duration); on for start <= t < start + duration; its work is external
static double el_joint_pulse(const Item &it, const double *P, const Vec &v, double t, Vec &f, double &p_nc) {
  if (P[1] <= t && t < P[1] + P[2]) {
    f[it.I[0]] += P[0];
    p_nc += P[0] * v[it.I[0]];
  }
  return 0.0;
}

// a timed force (world axes) at a frame's origin (control/disturbance.FramePush): ints (joint);
// doubles (F[3], start, duration, P[12]); its work is external
static double el_frame_push(const Model &m, Data &d, const Item &it, const double *P, const Vec &v, double t, Vec &f,
                            double &p_nc, Scratch &s) {
  if (!(P[3] <= t && t < P[3] + P[4])) return 0.0;
  frame_kin(m, d, it.I[0], P + 5, s.Ja);
  Eigen::Map<const Eigen::Vector3d> F(P);
  Vec g = s.Ja.topRows<3>().transpose() * F;
  f += g;
  p_nc += g.dot(v);
  return 0.0;
}

// friction on the rate of joint a relative to joint b (forces.RelativeJointFriction): ints (iv_a, iv_b);
// doubles (b, mu, v_eps); tau = -b w - mu tanh(w / v_eps), w = v_a - v_b, +tau on a, -tau on b; dissipated
static double el_relative_friction(const Item &it, const double *P, const Vec &v, Vec &f, double &p_nc) {
  const double w = v[it.I[0]] - v[it.I[1]];
  double tau = -P[0] * w;
  if (P[1] != 0.0) tau -= P[1] * std::tanh(w / P[2]);
  f[it.I[0]] += tau;
  f[it.I[1]] -= tau;
  p_nc += tau * w;
  return 0.0;
}

// all force elements at (q, v, t): their force into f (zeroed here), non-conservative power into p_nc;
// returns their stored energy. Needs computeJointJacobians at q.
static double elements(const Model &m, Data &d, const Plan &plan, const double *par, const Vec &q, const Vec &v,
                       double t, Vec &f, double &p_nc, Scratch &s) {
  f.setZero();
  p_nc = 0.0;
  double V = 0.0;
  for (const Item &it : plan.els) {
    const double *P = par + it.doff;
    switch (it.kind) {
    case E_JOINT_SPRING: V += el_joint_spring(it, P, q, v, f, p_nc); break;
    case E_SPRING_DAMPER: V += el_spring_damper(m, d, it, P, v, f, p_nc, s); break;
    case E_END_STOP: V += el_end_stop(it, P, q, v, f, p_nc); break;
    case E_BUSHING: V += el_bushing(m, d, it, P, v, f, p_nc, s); break;
    case E_GROUND_CONTACT: V += el_ground_contact(m, d, it, P, v, f, p_nc, s); break;
    case E_WHEEL_RAIL: V += el_wheel_rail(m, d, it, P, v, t, f, p_nc, s); break;
    case E_JOINT_PULSE: V += el_joint_pulse(it, P, v, t, f, p_nc); break;
    case E_FRAME_PUSH: V += el_frame_push(m, d, it, P, v, t, f, p_nc, s); break;
    case E_RELATIVE_FRICTION: V += el_relative_friction(it, P, v, f, p_nc); break;
    }
  }
  return V;
}

// rolling wheel (constraints.RollingWheel): ints (joint, rows); doubles (radius, n[3], axle[3] in the
// joint frame, T[rows x 3] row-major). Writes its rows of A (rows x nv) and, when drift is not null,
// Adot v. Needs computeJointJacobians at q (rows) and forwardKinematics(q, v, 0) (drift).
// Returns false when the wheel lies flat (its contact point is undefined).
static bool con_rolling_rows(const Model &m, Data &d, const Item &it, const double *P,
                             Eigen::Ref<Eigen::MatrixXd> A, Scratch &s) {
  const int jid = it.I[0], rows = it.I[1];
  const double radius = P[0];
  Eigen::Map<const Eigen::Vector3d> n(P + 1), axis(P + 4);
  Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> T(P + 7, rows, 3);
  const Eigen::Matrix3d &R = d.oMi[jid].rotation();
  Eigen::Vector3d a = R * axis, w = n - n.dot(a) * a;
  const double nw = w.norm();
  if (!(nw >= 1e-9)) return false;
  Eigen::Vector3d r = -radius * (w / nw);
  SE3 pl(Eigen::Matrix3d::Identity(), R.transpose() * r);
  s.Ja.setZero();
  getFrameJacobian(m, d, (JointIndex)jid, pl, LOCAL_WORLD_ALIGNED, s.Ja);
  A = T * s.Ja.topRows<3>();
  return true;
}

static bool con_rolling_drift(const Data &d, const Item &it, const double *P, Eigen::Ref<Vec> out) {
  const int jid = it.I[0], rows = it.I[1];
  const double radius = P[0];
  Eigen::Map<const Eigen::Vector3d> n(P + 1), axis(P + 4);
  Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> T(P + 7, rows, 3);
  const Eigen::Matrix3d &R = d.oMi[jid].rotation();
  Eigen::Vector3d a = R * axis, wv = n - n.dot(a) * a;
  const double nw = wv.norm();
  if (!(nw >= 1e-9)) return false;
  Eigen::Vector3d u = wv / nw, r = -radius * u;
  const Motion &vel = d.v[jid], &acc = d.a[jid];   // spatial, joint frame; acc at a = 0
  Eigen::Vector3d w = R * vel.angular(), wdot = R * acc.angular();
  Eigen::Vector3d pddot = R * (acc.linear() + vel.angular().cross(vel.linear()));
  // the contact point slides over the rim: u' from a' = w x a
  Eigen::Vector3d adot = w.cross(a);
  Eigen::Vector3d wv_dot = -n.dot(adot) * a - n.dot(a) * adot;
  Eigen::Vector3d udot = (wv_dot - u * u.dot(wv_dot)) / nw;
  Eigen::Vector3d rdot = -radius * udot;
  out = T * (pddot + wdot.cross(r) + w.cross(rdot));
  return true;
}

static int constraint_rows(const Plan &plan) {
  int m = 0;
  for (const Item &it : plan.cons) m += it.I[1];
  return m;
}

// the KKT solution by the range-space method (constraints._range_space): redundant rows removed
// first (SVD, constraints.independent_rows), then Cholesky of M and of S = A M^-1 A^T; M not positive
// definite: the whole KKT matrix by LU (constraints.constrained_acceleration's fallback).
static void kkt_solve(const Eigen::MatrixXd &M, const Vec &rhs, const Eigen::MatrixXd &A0, const Vec &drift0,
                      Vec &a) {
  const double RANK_RTOL = 1e-10;   // constraints.RANK_RTOL
  Eigen::MatrixXd A = A0;
  Vec drift = drift0;
  if (A0.rows() > 0) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A0, Eigen::ComputeThinU);
    const Vec &sv = svd.singularValues();
    int rank = 0;
    if (sv.size() && sv[0] > 0)
      for (int i = 0; i < sv.size(); ++i) rank += sv[i] > RANK_RTOL * sv[0];
    if (rank < A0.rows()) {
      Eigen::MatrixXd U = svd.matrixU().leftCols(rank);
      A = U.transpose() * A0;
      drift = U.transpose() * drift0;
    }
  }
  Eigen::LLT<Eigen::MatrixXd> cM(M);
  if (cM.info() == Eigen::Success) {
    Vec Minv_rhs = cM.solve(rhs);
    Eigen::MatrixXd Minv_AT = cM.solve(A.transpose());
    Eigen::MatrixXd S = A * Minv_AT;
    Eigen::LLT<Eigen::MatrixXd> cS(S);
    if (cS.info() == Eigen::Success) {
      Vec lam = cS.solve(-drift - A * Minv_rhs);
      a = Minv_rhs + Minv_AT * lam;
      return;
    }
  }
  const int n = M.rows(), mm = A.rows();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + mm, n + mm);
  K.topLeftCorner(n, n) = M;
  K.topRightCorner(n, mm) = A.transpose();
  K.bottomLeftCorner(mm, n) = A;
  Vec b(n + mm);
  b << rhs, -drift;
  a = K.partialPivLu().solve(b).head(n);
}

extern "C" {

int lz_abi_version() { return 2; }

// njoints includes the universe (index 0, ignored). Per joint i >= 1: parent[i], kind[i],
// axis[3 i..], placement[12 i..] (rotation row-major, then translation), inertia[10 i..]
// (mass, lever xyz, rotational inertia about the COM: xx, xy, xz, yy, yz, zz).
void *lz_new(int njoints, const int *parent, const int *kind, const double *axis, const double *placement,
             const double *inertia, const double *gravity, const double *armature, int chart_jac, char *err,
             int errlen) {
  try {
    Kernel *k = new Kernel();
    Model &m = k->model;
    for (int i = 1; i < njoints; ++i) {
      const double *P = placement + 12 * i;
      Eigen::Matrix3d R;
      R << P[0], P[1], P[2], P[3], P[4], P[5], P[6], P[7], P[8];
      SE3 M(R, Eigen::Vector3d(P[9], P[10], P[11]));
      Eigen::Vector3d ax(axis[3 * i], axis[3 * i + 1], axis[3 * i + 2]);
      JointIndex j = add_joint(m, parent[i], kind[i], ax, M, "j" + std::to_string(i));
      if (j == 0) {
        delete k;
        set_err(err, errlen, "unsupported joint kind code " + std::to_string(kind[i]));
        return nullptr;
      }
      const double *I = inertia + 10 * i;
      Eigen::Matrix3d Ic;
      Ic << I[4], I[5], I[6], I[5], I[7], I[8], I[6], I[8], I[9];
      m.appendBodyToJoint(j, Inertia(I[0], Eigen::Vector3d(I[1], I[2], I[3]), Ic), SE3::Identity());
    }
    m.gravity.linear(Eigen::Vector3d(gravity[0], gravity[1], gravity[2]));
    m.armature = CMap(armature, m.nv);
    k->chart_jac = chart_jac != 0;
    return k;
  } catch (const std::exception &e) {
    set_err(err, errlen, e.what());
    return nullptr;
  }
}

void lz_free(void *h) { delete static_cast<Kernel *>(h); }

void lz_sizes(void *h, int *out) {
  Kernel *k = static_cast<Kernel *>(h);
  out[0] = k->model.nq;
  out[1] = k->model.nv;
  out[2] = k->model.njoints;
}

// ABA at one state (the Python side's equality check of the rebuilt model).
void lz_aba(void *h, const double *q, const double *v, const double *tau, double *a) {
  Kernel *k = static_cast<Kernel *>(h);
  Data d(k->model);
  Eigen::Map<Vec>(a, k->model.nv) = aba(k->model, d, CMap(q, k->model.nq), CMap(v, k->model.nv),
                                        CMap(tau, k->model.nv));
}

// The right-hand side of one trajectory (one row): the plant's components, its friction and held
// input; per-thread scratch. eval() is the RK4 stage and the adaptive integrator's f(t, y).
struct Rhs {
  const Model &m;
  const Plan &plan;
  bool chart, has_el, has_con, has_pm, has_mu = false;
  Data &d;
  Scratch sc;
  Vec q, tin, b, mu, tau, tfr, ve, zero, drift;
  Eigen::MatrixXd A, J;
  double eps = 1.0;
  const double *P = nullptr;

  Rhs(const Model &m_, const Plan &plan_, bool chart_, Data &d_)
      : m(m_), plan(plan_), chart(chart_), has_el(!plan_.els.empty()), has_con(!plan_.cons.empty()),
        has_pm(plan_.pm), d(d_) {
    const int nv = m.nv;
    sc.init(nv);
    q.resize(m.nq);
    tin.resize(nv); b.resize(nv); mu.resize(nv); tau.resize(nv); tfr.resize(nv); ve.resize(nv);
    zero = Vec::Zero(nv);
    const int mc = constraint_rows(plan);
    A.resize(mc, nv);
    drift.resize(mc);
    // dIntegrate writes each joint's diagonal block only: the rest must be zero (block-diagonal)
    J = Eigen::MatrixXd::Zero(nv, nv);
  }

  // the row's inputs, friction coefficients and component parameters
  void set_row(int r, const double *tau_in, int tau_rows, const double *damping, int damping_rows,
               const double *coulomb, int coulomb_rows, const double *v_eps, int v_eps_rows, const double *par,
               int par_rows, int par_len) {
    const int nv = m.nv;
    tin = CMap(tau_in + (size_t)(tau_rows > 1 ? r : 0) * nv, nv);
    b = CMap(damping + (size_t)(damping_rows > 1 ? r : 0) * nv, nv);
    has_mu = coulomb != nullptr;
    if (has_mu) mu = CMap(coulomb + (size_t)(coulomb_rows > 1 ? r : 0) * nv, nv);
    eps = v_eps[v_eps_rows > 1 ? r : 0];
    P = par ? par + (size_t)(par_rows > 1 ? r : 0) * par_len : nullptr;
  }

  // stored energy of the force elements at (q, v) (their springs; 0 without elements)
  double stored(const Vec &qs, const Vec &vs) {
    if (!has_el) return 0.0;
    double pnc;   // no stored energy depends on t (a rail profile's work is external)
    computeJointJacobians(m, d, qs);
    return elements(m, d, plan, P, qs, vs, 0.0, sc.fel, pnc, sc);
  }

  // at chart point delta around qa, velocity vel, time t, prescribed values pmv (or null):
  // (d delta, dv, powers (input, friction, external)); false where undefined (a wheel lying flat)
  bool eval(const Vec &qa, const Vec &delta, const Vec &vel, double t, const double *pmv, Vec &ddelta, Vec &dvel,
            double *pw, bool at_qa) {
    if (at_qa)
      q = qa;  // the first stage: delta = 0 exactly (integrate would return qa itself)
    else
      integrate(m, qa, delta, q);
    // the chart's rate uses the integrated velocity; the dynamics the prescribed one
    if (chart && !at_qa) {
      dIntegrate(m, qa, delta, J, ARG1);
      ddelta = J.partialPivLu().solve(vel);
    } else {
      ddelta = vel;
    }
    ve = vel;
    if (has_pm) {
      for (int j = 0; j < plan.pm_nq; ++j) q[plan.pm_iq[j]] = pmv[j];
      for (int j = 0; j < plan.pm_nv; ++j) ve[plan.pm_iv[j]] = pmv[plan.pm_nq + j];
    }
    tfr = -b.cwiseProduct(ve);
    if (has_mu) tfr -= mu.cwiseProduct((ve / eps).array().tanh().matrix());
    tau = tin + tfr;
    pw[0] = tin.dot(ve);
    pw[1] = tfr.dot(ve);
    pw[2] = 0.0;
    if (has_el || has_con) computeJointJacobians(m, d, q);
    if (has_el) {
      elements(m, d, plan, P, q, ve, t, sc.fel, pw[2], sc);
      tau += sc.fel;
    }
    if (!has_con && !has_pm) {
      dvel = aba(m, d, q, ve, tau);
      return true;
    }
    int row = 0;
    for (const Item &it : plan.cons) {
      if (!con_rolling_rows(m, d, it, P + it.doff, A.middleRows(row, it.I[1]), sc)) return false;
      row += it.I[1];
    }
    if (has_con) {
      forwardKinematics(m, d, q, ve, zero);
      row = 0;
      for (const Item &it : plan.cons) {
        con_rolling_drift(d, it, P + it.doff, drift.segment(row, it.I[1]));
        row += it.I[1];
      }
    }
    crba(m, d, q);
    sc.M = d.M;
    sc.M.triangularView<Eigen::StrictlyLower>() = sc.M.transpose();
    sc.h = nonLinearEffects(m, d, q, ve);
    if (has_con) {
      kkt_solve(sc.M, tau - sc.h, A, drift, dvel);
      return true;
    }
    // prescribed coordinates b: M_ff a_f = tau_f - h_f - M_fb a_b; the drive's force f_b does work
    const int nb = plan.pm_nv, nf = (int)plan.pm_free.size();
    Eigen::MatrixXd Mff(nf, nf), Mfb(nf, nb);
    Vec rf(nf), ab(nb);
    for (int j = 0; j < nb; ++j) ab[j] = pmv[plan.pm_nq + nb + j];
    for (int i = 0; i < nf; ++i) {
      const int fi = plan.pm_free[i];
      rf[i] = tau[fi] - sc.h[fi];
      for (int j = 0; j < nf; ++j) Mff(i, j) = sc.M(fi, plan.pm_free[j]);
      for (int j = 0; j < nb; ++j) Mfb(i, j) = sc.M(fi, plan.pm_iv[j]);
    }
    Vec af = Mff.partialPivLu().solve(rf - Mfb * ab);
    for (int i = 0; i < nf; ++i) dvel[plan.pm_free[i]] = af[i];
    for (int j = 0; j < nb; ++j) dvel[plan.pm_iv[j]] = ab[j];
    for (int j = 0; j < nb; ++j) {
      const int bj = plan.pm_iv[j];
      const double fb = sc.M.row(bj).dot(dvel) + sc.h[bj] - tau[bj];
      pw[2] += fb * ve[bj];
    }
    return true;
  }
};

static bool check_plan(const Model &m, const int *ints, int nints, int nv, int par_len, const double *pm, Plan &plan,
                       char *err, int errlen) {
  std::string perr;
  if (!parse_plan(m, ints, nints, nv, plan, perr) || plan.ndbl > par_len || (plan.pm && !pm)) {
    set_err(err, errlen, perr.empty() ? "item table needs more parameters than given" : perr);
    return false;
  }
  return true;
}

// B trajectories, nsteps RK4 steps of sizes hs[0..nsteps) starting at times ts (NULL: 0), inputs held:
// tau_in (rows, nv) with rows 1 (shared) or B. Friction per row: -damping v - coulomb tanh(v / v_eps)
// (coulomb may be NULL). Plant components (force elements, rolling constraints, prescribed motion)
// by the item table ints[0..nints) (parse_plan) with doubles par (par_rows 1 or B, par_len each);
// prescribed motion: pm (nsteps, 3, nq_b + 2 nv_b), the prescribed (q_b, v_b, a_b) at each step's
// three stage times (t, t + h/2, the float below t + h), shared by all rows.
// State (Q (B, nq), V (B, nv), W (B, 3): input, friction, external work) advances in place.
// rec_idx (nrec, ascending in [0, nsteps]): record the state after that many steps into
// Qrec/Vrec/Wrec (nrec, B, .) and, if Erec is not NULL, (kinetic, potential + stored) energy into
// Erec (nrec, B, 2). A step ending non-finite or faster than max_speed (or where the right-hand side
// is undefined) stops that row before the step: fail[row] is the step's index (else -1). Returns the
// number of failed rows (-1: a bad item table, the reason in err).
int lz_rk4(void *h, int B, int nthreads, double *Q, double *V, double *W, const double *tau_in, int tau_rows,
           const double *damping, int damping_rows, const double *coulomb, int coulomb_rows, const double *v_eps,
           int v_eps_rows, const int *ints, int nints, const double *par, int par_rows, int par_len,
           const double *pm, int nsteps, const double *ts, const double *hs, int nrec, const int *rec_idx,
           double *Qrec, double *Vrec, double *Wrec, double *Erec, double max_speed, int *fail, char *err,
           int errlen) {
  Kernel *k = static_cast<Kernel *>(h);
  const Model &m = k->model;
  const int nq = m.nq, nv = m.nv;
  Plan plan;
  if (!check_plan(m, ints, nints, nv, par_len, pm, plan, err, errlen)) return -1;
  const int pm_len = plan.pm_nq + 2 * plan.pm_nv;
  int nfail = 0;
#ifdef _OPENMP
  if (nthreads < 1) nthreads = 1;
#pragma omp parallel num_threads(nthreads) reduction(+ : nfail)
#endif
  {
    std::unique_ptr<Data> data = k->take();
    Rhs f(m, plan, k->chart_jac, *data);
    Vec qa(nq), qn(nq), v(nv), dl(nv), vv(nv), Wv(3), dk[4], vk[4];
    double wk[4][3];
    for (int s = 0; s < 4; ++s) {
      dk[s].resize(nv);
      vk[s].resize(nv);
    }
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
    for (int r = 0; r < B; ++r) {
      fail[r] = -1;
      qa = CMap(Q + (size_t)r * nq, nq);
      v = CMap(V + (size_t)r * nv, nv);
      Wv = CMap(W + (size_t)r * 3, 3);
      f.set_row(r, tau_in, tau_rows, damping, damping_rows, coulomb, coulomb_rows, v_eps, v_eps_rows, par, par_rows,
                par_len);
      int ri = 0;
      auto record = [&](int step) {
        while (ri < nrec && rec_idx[ri] == step) {
          size_t o = (size_t)ri * B + r;
          Eigen::Map<Vec>(Qrec + o * nq, nq) = qa;
          Eigen::Map<Vec>(Vrec + o * nv, nv) = v;
          Eigen::Map<Vec>(Wrec + o * 3, 3) = Wv;
          if (Erec) {
            computeMechanicalEnergy(m, f.d, qa, v);  // one kinematics pass for both
            Erec[2 * o] = f.d.kinetic_energy;
            Erec[2 * o + 1] = f.d.potential_energy;
            Erec[2 * o + 1] += f.stored(qa, v);
          }
          ++ri;
        }
      };
      record(0);
      for (int s = 0; s < nsteps; ++s) {
        const double hh = hs[s], t0 = ts ? ts[s] : 0.0;
        const double tm = t0 + hh / 2, te = std::nextafter(t0 + hh, t0);
        const double *p0 = plan.pm ? pm + (size_t)s * 3 * pm_len : nullptr;
        const double *p1 = plan.pm ? p0 + pm_len : nullptr, *p2 = plan.pm ? p0 + 2 * pm_len : nullptr;
        bool ok = true;
        dl.setZero();
        ok &= f.eval(qa, dl, v, t0, p0, dk[0], vk[0], wk[0], true);
        dl = 0.5 * hh * dk[0];
        vv = v + 0.5 * hh * vk[0];
        ok &= f.eval(qa, dl, vv, tm, p1, dk[1], vk[1], wk[1], false);
        dl = 0.5 * hh * dk[1];
        vv = v + 0.5 * hh * vk[1];
        ok &= f.eval(qa, dl, vv, tm, p1, dk[2], vk[2], wk[2], false);
        dl = hh * dk[2];
        vv = v + hh * vk[2];
        ok &= f.eval(qa, dl, vv, te, p2, dk[3], vk[3], wk[3], false);
        dl = hh / 6 * (dk[0] + 2 * dk[1] + 2 * dk[2] + dk[3]);
        vv = v + hh / 6 * (vk[0] + 2 * vk[1] + 2 * vk[2] + vk[3]);
        bool bad = !ok || !(dl.allFinite() && vv.allFinite()) || vv.cwiseAbs().maxCoeff() > max_speed;
        if (bad) {
          fail[r] = s;
          ++nfail;
          break;
        }
        for (int c = 0; c < 3; ++c)
          Wv[c] += hh / 6 * (wk[0][c] + 2 * wk[1][c] + 2 * wk[2][c] + wk[3][c]);
        integrate(m, qa, dl, qn);
        qa = qn;
        v = vv;
        record(s + 1);
      }
      Eigen::Map<Vec>(Q + (size_t)r * nq, nq) = qa;
      Eigen::Map<Vec>(V + (size_t)r * nv, nv) = v;
      Eigen::Map<Vec>(W + (size_t)r * 3, 3) = Wv;
    }
    k->give(std::move(data));
  }
  return nfail;
}

// The right-hand side alone, for B rows at (Q, V) (the chart at q itself: d delta = v) and time t,
// inputs tau_in and the components of lz_rk4 (pm: one (nq_b + 2 nv_b) vector at t, shared): the
// accelerations into Aout (B, nv), the powers (input, friction, external) into Pout (B, 3) and, if
// Eout is not NULL, the energy (kinetic, potential + stored) into Eout (B, 2). Returns -1 on a bad
// item table (reason in err), else the number of rows where it is undefined (their Aout is NaN).
int lz_rhs(void *h, int B, const double *Q, const double *V, double t, const double *tau_in, int tau_rows,
           const double *damping, int damping_rows, const double *coulomb, int coulomb_rows, const double *v_eps,
           int v_eps_rows, const int *ints, int nints, const double *par, int par_rows, int par_len,
           const double *pm, double *Aout, double *Pout, double *Eout, char *err, int errlen) {
  Kernel *k = static_cast<Kernel *>(h);
  const Model &m = k->model;
  const int nq = m.nq, nv = m.nv;
  Plan plan;
  if (!check_plan(m, ints, nints, nv, par_len, pm, plan, err, errlen)) return -1;
  std::unique_ptr<Data> data = k->take();
  Rhs f(m, plan, false, *data);
  Vec qa(nq), v(nv), dl = Vec::Zero(nv), dd(nv), a(nv);
  int bad = 0;
  for (int r = 0; r < B; ++r) {
    qa = CMap(Q + (size_t)r * nq, nq);
    v = CMap(V + (size_t)r * nv, nv);
    f.set_row(r, tau_in, tau_rows, damping, damping_rows, coulomb, coulomb_rows, v_eps, v_eps_rows, par, par_rows,
              par_len);
    double pw[3];
    if (!f.eval(qa, dl, v, t, pm, dd, a, pw, true)) {
      a.setConstant(NAN);
      ++bad;
    }
    Eigen::Map<Vec>(Aout + (size_t)r * nv, nv) = a;
    for (int c = 0; c < 3; ++c) Pout[3 * r + c] = pw[c];
    if (Eout) {
      computeMechanicalEnergy(m, f.d, qa, v);
      Eout[2 * r] = f.d.kinetic_energy;
      Eout[2 * r + 1] = f.d.potential_energy + f.stored(qa, v);
    }
  }
  k->give(std::move(data));
  return bad;
}

}  // extern "C"
