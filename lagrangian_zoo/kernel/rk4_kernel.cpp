// Compiled RK4 kernel of lagrangian-zoo: the fixed-step Runge-Kutta-Munthe-Kaas integrator of
// lagrangian_zoo/simulate.py (and batch.py), for plain plants (ABA + viscous + regularised Coulomb
// joint friction, inputs held over each call), with no Python in the per-step loop.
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

#include <cmath>
#include <cstring>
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

extern "C" {

int lz_abi_version() { return 1; }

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

// B trajectories, nsteps RK4 steps of sizes hs[0..nsteps), inputs held: tau_in (rows, nv) with rows
// 1 (shared) or B. Friction per row: -damping v - coulomb tanh(v / v_eps) (coulomb may be NULL).
// State (Q (B, nq), V (B, nv), W (B, 3): input, friction, external work) advances in place.
// rec_idx (nrec, ascending in [0, nsteps]): record the state after that many steps into
// Qrec/Vrec/Wrec (nrec, B, .) and, if Erec is not NULL, (kinetic, potential) energy into Erec (nrec, B, 2).
// A step ending non-finite or faster than max_speed stops that row before the step: fail[row] is
// the step's index (else -1). Returns the number of failed rows.
int lz_rk4(void *h, int B, int nthreads, double *Q, double *V, double *W, const double *tau_in, int tau_rows,
           const double *damping, int damping_rows, const double *coulomb, int coulomb_rows, const double *v_eps,
           int v_eps_rows, int nsteps, const double *hs, int nrec, const int *rec_idx, double *Qrec, double *Vrec,
           double *Wrec, double *Erec, double max_speed, int *fail) {
  Kernel *k = static_cast<Kernel *>(h);
  const Model &m = k->model;
  const int nq = m.nq, nv = m.nv;
  const bool chart = k->chart_jac;
  int nfail = 0;
#ifdef _OPENMP
  if (nthreads < 1) nthreads = 1;
#pragma omp parallel num_threads(nthreads) reduction(+ : nfail)
#endif
  {
    Data d(m);
    Vec qa(nq), q(nq), v(nv), tin(nv), b(nv), mu(nv), tau(nv), tfr(nv);
    Vec dl(nv), vv(nv), Wv(3), dk[4], vk[4];
    double wk[4][3];
    for (int s = 0; s < 4; ++s) {
      dk[s].resize(nv);
      vk[s].resize(nv);
    }
    // dIntegrate writes each joint's diagonal block only: the rest must be zero (block-diagonal)
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(nv, nv);
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
    for (int r = 0; r < B; ++r) {
      fail[r] = -1;
      qa = CMap(Q + (size_t)r * nq, nq);
      v = CMap(V + (size_t)r * nv, nv);
      Wv = CMap(W + (size_t)r * 3, 3);
      tin = CMap(tau_in + (size_t)(tau_rows > 1 ? r : 0) * nv, nv);
      b = CMap(damping + (size_t)(damping_rows > 1 ? r : 0) * nv, nv);
      const bool has_mu = coulomb != nullptr;
      if (has_mu) mu = CMap(coulomb + (size_t)(coulomb_rows > 1 ? r : 0) * nv, nv);
      const double eps = v_eps[v_eps_rows > 1 ? r : 0];
      int ri = 0;
      auto record = [&](int step) {
        while (ri < nrec && rec_idx[ri] == step) {
          size_t o = (size_t)ri * B + r;
          Eigen::Map<Vec>(Qrec + o * nq, nq) = qa;
          Eigen::Map<Vec>(Vrec + o * nv, nv) = v;
          Eigen::Map<Vec>(Wrec + o * 3, 3) = Wv;
          if (Erec) {
            computeMechanicalEnergy(m, d, qa, v);  // one kinematics pass for both
            Erec[2 * o] = d.kinetic_energy;
            Erec[2 * o + 1] = d.potential_energy;
          }
          ++ri;
        }
      };
      // the right-hand side at chart point delta, velocity vel: (d delta, dv, powers)
      auto rhs = [&](const Vec &delta, const Vec &vel, Vec &ddelta, Vec &dvel, double *pw, bool at_qa) {
        if (at_qa)
          q = qa;  // the first stage: delta = 0 exactly (integrate would return qa itself)
        else
          integrate(m, qa, delta, q);
        tfr = -b.cwiseProduct(vel);
        if (has_mu) tfr -= mu.cwiseProduct((vel / eps).array().tanh().matrix());
        tau = tin + tfr;
        dvel = aba(m, d, q, vel, tau);
        pw[0] = tin.dot(vel);
        pw[1] = tfr.dot(vel);
        pw[2] = 0.0;
        if (chart && !at_qa) {
          dIntegrate(m, qa, delta, J, ARG1);
          ddelta = J.partialPivLu().solve(vel);
        } else {
          ddelta = vel;
        }
      };
      record(0);
      for (int s = 0; s < nsteps; ++s) {
        const double hh = hs[s];
        dl.setZero();
        rhs(dl, v, dk[0], vk[0], wk[0], true);
        dl = 0.5 * hh * dk[0];
        vv = v + 0.5 * hh * vk[0];
        rhs(dl, vv, dk[1], vk[1], wk[1], false);
        dl = 0.5 * hh * dk[1];
        vv = v + 0.5 * hh * vk[1];
        rhs(dl, vv, dk[2], vk[2], wk[2], false);
        dl = hh * dk[2];
        vv = v + hh * vk[2];
        rhs(dl, vv, dk[3], vk[3], wk[3], false);
        dl = hh / 6 * (dk[0] + 2 * dk[1] + 2 * dk[2] + dk[3]);
        vv = v + hh / 6 * (vk[0] + 2 * vk[1] + 2 * vk[2] + vk[3]);
        bool bad = !(dl.allFinite() && vv.allFinite()) || vv.cwiseAbs().maxCoeff() > max_speed;
        if (bad) {
          fail[r] = s;
          ++nfail;
          break;
        }
        for (int c = 0; c < 3; ++c)
          Wv[c] += hh / 6 * (wk[0][c] + 2 * wk[1][c] + 2 * wk[2][c] + wk[3][c]);
        integrate(m, qa, dl, q);
        qa = q;
        v = vv;
        record(s + 1);
      }
      Eigen::Map<Vec>(Q + (size_t)r * nq, nq) = qa;
      Eigen::Map<Vec>(V + (size_t)r * nv, nv) = v;
      Eigen::Map<Vec>(W + (size_t)r * 3, 3) = Wv;
    }
  }
  return nfail;
}

}  // extern "C"
