// SPDX-License-Identifier: Apache-2.0
// PAMPC model (B.3–B.10): the model equations are written once as templates on the scalar and
// evaluated either on double or on a forward-mode AutoDiff scalar carrying the 14 directional
// derivatives d/d[x; u], so RK4 and perception Jacobians are exact and allocation-free.
#include "pipelines/control/pampc/pampc_model.hpp"

#include <cmath>

#include <Eigen/Geometry>
#include <unsupported/Eigen/AutoDiff>

#include "core/msg/camera.hpp"

namespace swiftlet::control::pampc {

namespace {

constexpr int kNxu = kNx + kNu;
using Ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, kNxu, 1>>;

template <class T> using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T> using State = Eigen::Matrix<T, kNx, 1>;
template <class T> using Input = Eigen::Matrix<T, kNu, 1>;

// R(q) x for q = (w, x, y, z) without forming R; the polynomial form is a rotation only for
// unit q, which is what the thesis' Q of B.3.1 assumes as well.
template <class T> Vec3<T> rotate(const T& w, const T& a, const T& b, const T& c, const Vec3<T>& v) {
  Vec3<T> out;
  out(0) = (1.0 - 2.0 * (b * b + c * c)) * v(0) + 2.0 * (a * b - w * c) * v(1) + 2.0 * (a * c + w * b) * v(2);
  out(1) = 2.0 * (a * b + w * c) * v(0) + (1.0 - 2.0 * (a * a + c * c)) * v(1) + 2.0 * (b * c - w * a) * v(2);
  out(2) = 2.0 * (a * c - w * b) * v(0) + 2.0 * (b * c + w * a) * v(1) + (1.0 - 2.0 * (a * a + b * b)) * v(2);
  return out;
}

// R(q)^T v.
template <class T> Vec3<T> rotate_inv(const T& w, const T& a, const T& b, const T& c, const Vec3<T>& v) {
  return rotate<T>(w, T(-a), T(-b), T(-c), v);
}

template <class T> Vec3<T> mul(const Eigen::Matrix3d& M, const Vec3<T>& v) {
  Vec3<T> out;
  for (int i = 0; i < 3; ++i) out(i) = M(i, 0) * v(0) + M(i, 1) * v(1) + M(i, 2) * v(2);
  return out;
}

template <class T> Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
  Vec3<T> out;
  out(0) = a(1) * b(2) - a(2) * b(1);
  out(1) = a(2) * b(0) - a(0) * b(2);
  out(2) = a(0) * b(1) - a(1) * b(0);
  return out;
}

// B.3: p_dot = v, q_dot = 1/2 Lambda(omega) q (B.2), v_dot = g + q (.) [0, 0, c].
template <class T> State<T> f(const State<T>& x, const Input<T>& u, double g) {
  const T& w = x(3);
  const T& a = x(4);
  const T& b = x(5);
  const T& c = x(6);
  const T& thrust = u(0);
  const T& wx = u(1);
  const T& wy = u(2);
  const T& wz = u(3);
  State<T> dx;
  dx(0) = x(7);
  dx(1) = x(8);
  dx(2) = x(9);
  dx(3) = 0.5 * (-wx * a - wy * b - wz * c);
  dx(4) = 0.5 * (wx * w + wz * b - wy * c);
  dx(5) = 0.5 * (wy * w - wz * a + wx * c);
  dx(6) = 0.5 * (wz * w + wy * a - wx * b);
  // Third column of R(q) scaled by c.
  dx(7) = 2.0 * (a * c + w * b) * thrust;
  dx(8) = 2.0 * (b * c - w * a) * thrust;
  dx(9) = (1.0 - 2.0 * (a * a + b * b)) * thrust - g;
  return dx;
}

template <class T> State<T> rk4_step(const State<T>& x, const Input<T>& u, double dt, double g) {
  const State<T> k1 = f<T>(x, u, g);
  State<T> xs;
  for (int i = 0; i < kNx; ++i) xs(i) = x(i) + (0.5 * dt) * k1(i);
  const State<T> k2 = f<T>(xs, u, g);
  for (int i = 0; i < kNx; ++i) xs(i) = x(i) + (0.5 * dt) * k2(i);
  const State<T> k3 = f<T>(xs, u, g);
  for (int i = 0; i < kNx; ++i) xs(i) = x(i) + dt * k3(i);
  const State<T> k4 = f<T>(xs, u, g);
  State<T> out;
  for (int i = 0; i < kNx; ++i) out(i) = x(i) + (dt / 6.0) * (k1(i) + 2.0 * k2(i) + 2.0 * k3(i) + k4(i));
  return out;
}

template <class T> struct CameraPoint {
  Vec3<T> p;      // C_p_f (B.4)
  Vec3<T> p_dot;  // its time derivative (B.8–B.9)
};

// B.4: C_p_f = R_CB (R_WB^T (W_p_f - p_WB) - p_BC). Differentiating with R_WB_dot = R_WB [omega]x
// for the static point gives
//   C_p_f_dot = R_CB (-omega_B x R_WB^T (W_p_f - p_WB) - R_WB^T v_WB) = -Omega_C x C_p_f - C_v_WC,
// which is B.8–B.9 (their 1/2 Lambda(Omega_C) notation stands for this cross product).
template <class T> CameraPoint<T> camera_point(const State<T>& x, const Input<T>& u,
                                               const Eigen::Vector3d& p_f_W, const Eigen::Vector3d& p_BC,
                                               const Eigen::Matrix3d& R_CB) {
  Vec3<T> d;
  for (int i = 0; i < 3; ++i) d(i) = p_f_W(i) - x(i);
  const Vec3<T> v(x(7), x(8), x(9));
  const Vec3<T> omega(u(1), u(2), u(3));
  const Vec3<T> p_fB = rotate_inv<T>(x(3), x(4), x(5), x(6), d);
  const Vec3<T> v_B = rotate_inv<T>(x(3), x(4), x(5), x(6), v);
  Vec3<T> rel;
  for (int i = 0; i < 3; ++i) rel(i) = p_fB(i) - p_BC(i);
  Vec3<T> rate = cross<T>(omega, p_fB);
  for (int i = 0; i < 3; ++i) rate(i) = -rate(i) - v_B(i);
  return {mul<T>(R_CB, rel), mul<T>(R_CB, rate)};
}

// B.5–B.6 with f_x = f_y = 1 (normalized image plane): s = [x/z, y/z], s_dot by the quotient rule.
template <class T> Eigen::Matrix<T, kNz, 1> project(const CameraPoint<T>& cp) {
  const T inv_z = 1.0 / cp.p(2);
  const T inv_z2 = inv_z * inv_z;
  Eigen::Matrix<T, kNz, 1> z;
  z(0) = cp.p(0) * inv_z;
  z(1) = cp.p(1) * inv_z;
  z(2) = (cp.p_dot(0) * cp.p(2) - cp.p(0) * cp.p_dot(2)) * inv_z2;
  z(3) = (cp.p_dot(1) * cp.p(2) - cp.p(1) * cp.p_dot(2)) * inv_z2;
  return z;
}

void seed(const StateVec& x, const InputVec& u, State<Ad>& xa, Input<Ad>& ua) {
  for (int i = 0; i < kNx; ++i) xa(i) = Ad(x(i), kNxu, i);
  for (int j = 0; j < kNu; ++j) ua(j) = Ad(u(j), kNxu, kNx + j);
}

}  // namespace

Eigen::Vector4d camera_forward_tilted_down(double tilt_rad) {
  msg::CameraDescription cam;
  cam.tilt_down_deg = tilt_rad * 180.0 / M_PI;
  return cam.q_BC_wxyz();
}

PampcModel::PampcModel(const PampcModelParams& params) : params_(params) {
  const Eigen::Quaterniond q_BC =
      Eigen::Quaterniond(params.q_BC(0), params.q_BC(1), params.q_BC(2), params.q_BC(3)).normalized();
  R_CB_ = q_BC.toRotationMatrix().transpose();
}

StageWeights PampcModel::stage_weights() const { return {params_.q_x, params_.q_p, params_.r_u}; }

StageWeights PampcModel::terminal_weights() const {
  return {params_.q_x_terminal, PerceptionVec::Zero(), InputVec::Zero()};
}

StateVec PampcModel::dynamics(const StateVec& x, const InputVec& u) const {
  return f<double>(x, u, params_.gravity_mps2);
}

StateVec PampcModel::rk4(const StateVec& x, const InputVec& u) const {
  return rk4_step<double>(x, u, params_.dt_s, params_.gravity_mps2);
}

StateVec PampcModel::rk4(const StateVec& x, const InputVec& u, double h) const {
  return rk4_step<double>(x, u, h, params_.gravity_mps2);
}

void PampcModel::rk4(const StateVec& x, const InputVec& u, StateVec& x_next, MatrixXX& A,
                     MatrixXU& B) const {
  State<Ad> xa;
  Input<Ad> ua;
  seed(x, u, xa, ua);
  const State<Ad> xn = rk4_step<Ad>(xa, ua, params_.dt_s, params_.gravity_mps2);
  for (int i = 0; i < kNx; ++i) {
    x_next(i) = xn(i).value();
    A.row(i) = xn(i).derivatives().head<kNx>().transpose();
    B.row(i) = xn(i).derivatives().tail<kNu>().transpose();
  }
}

Eigen::Vector3d PampcModel::point_in_camera(const StateVec& x) const {
  return camera_point<double>(x, InputVec::Zero(), params_.p_f_W, params_.p_BC_m, R_CB_).p;
}

PerceptionVec PampcModel::perception_value(const StateVec& x, const InputVec& u) const {
  const CameraPoint<double> cp = camera_point<double>(x, u, params_.p_f_W, params_.p_BC_m, R_CB_);
  if (!(cp.p(2) >= params_.cost_depth_min_m)) return PerceptionVec::Zero();
  return project<double>(cp);
}

Perception PampcModel::perception(const StateVec& x, const InputVec& u) const {
  State<Ad> xa;
  Input<Ad> ua;
  seed(x, u, xa, ua);
  const CameraPoint<Ad> cp = camera_point<Ad>(xa, ua, params_.p_f_W, params_.p_BC_m, R_CB_);
  Perception out;
  for (int i = 0; i < 3; ++i) out.p_f_C(i) = cp.p(i).value();
  out.ddepth_dx = cp.p(2).derivatives().head<kNx>().transpose();
  // Behind (or too close to) the camera the projection flips sign or blows up: report no
  // perception residual there so the stage falls back to the action cost alone.
  out.in_front = out.p_f_C(2) >= params_.cost_depth_min_m;
  if (!out.in_front) return out;
  const Eigen::Matrix<Ad, kNz, 1> z = project<Ad>(cp);
  for (int i = 0; i < kNz; ++i) {
    out.z(i) = z(i).value();
    out.dz_dx.row(i) = z(i).derivatives().head<kNx>().transpose();
    out.dz_du.row(i) = z(i).derivatives().tail<kNu>().transpose();
  }
  return out;
}

void PampcModel::linearize_stage(const StateVec& x_k, const InputVec& u_k, const StateVec& x_k1,
                                 const StageReference& ref, const StageWeights& w, StageQp& qp) const {
  StateVec x_next;
  rk4(x_k, u_k, x_next, qp.A, qp.B);
  qp.b = x_next - x_k1;

  const Perception per = perception(x_k, u_k);
  qp.perception_active = per.in_front;
  const StateVec rx = x_k - ref.x_ref;
  const InputVec ru = u_k - ref.u_ref;
  // r = [x - x_ref; z; u - u_ref], J = [I 0; dz_dx dz_du; 0 I], W = diag(q_x, q_p, r_u):
  // Hessian J'WJ and gradient J'Wr split into the Q, S, R, q, r blocks.
  qp.Q = w.q_x.asDiagonal();
  qp.R = w.r_u.asDiagonal();
  qp.q = w.q_x.cwiseProduct(rx);
  qp.r = w.r_u.cwiseProduct(ru);
  qp.cost = 0.5 * (rx.dot(qp.q) + ru.dot(qp.r));
  if (per.in_front) {
    const MatrixZX WJx = w.q_p.asDiagonal() * per.dz_dx;
    const MatrixZU WJu = w.q_p.asDiagonal() * per.dz_du;
    const PerceptionVec Wz = w.q_p.cwiseProduct(per.z);
    qp.Q.noalias() += per.dz_dx.transpose() * WJx;
    qp.S.noalias() = per.dz_du.transpose() * WJx;
    qp.R.noalias() += per.dz_du.transpose() * WJu;
    qp.q.noalias() += per.dz_dx.transpose() * Wz;
    qp.r.noalias() += per.dz_du.transpose() * Wz;
    qp.cost += 0.5 * per.z.dot(Wz);
  } else {
    qp.S.setZero();
  }
}

double PampcModel::linearize_terminal(const StateVec& x_n, const StateVec& x_ref, const StateVec& q_x,
                                      MatrixXX& Q, StateVec& q) const {
  const StateVec rx = x_n - x_ref;
  Q = q_x.asDiagonal();
  q = q_x.cwiseProduct(rx);
  return 0.5 * rx.dot(q);
}

double PampcModel::stage_cost(const StateVec& x, const InputVec& u, const StageReference& ref,
                              const StageWeights& w) const {
  const StateVec rx = x - ref.x_ref;
  const InputVec ru = u - ref.u_ref;
  const PerceptionVec z = perception_value(x, u);
  return 0.5 * (rx.dot(w.q_x.cwiseProduct(rx)) + ru.dot(w.r_u.cwiseProduct(ru)) +
                z.dot(w.q_p.cwiseProduct(z)));
}

DepthConstraint PampcModel::depth_constraint(const StateVec& x_k) const {
  State<Ad> xa;
  Input<Ad> ua;
  seed(x_k, InputVec::Zero(), xa, ua);
  const CameraPoint<Ad> cp = camera_point<Ad>(xa, ua, params_.p_f_W, params_.p_BC_m, R_CB_);
  DepthConstraint out;
  out.depth_m = cp.p(2).value();
  out.row = cp.p(2).derivatives().head<kNx>().transpose();
  out.lower = params_.depth_min_m - out.depth_m;
  return out;
}

void PampcModel::input_bounds(const InputVec& u_k, InputVec& du_lower, InputVec& du_upper) const {
  du_lower(0) = params_.c_min_mps2 - u_k(0);
  du_upper(0) = params_.c_max_mps2 - u_k(0);
  du_lower.tail<3>() = -params_.omega_max_radps - u_k.tail<3>();
  du_upper.tail<3>() = params_.omega_max_radps - u_k.tail<3>();
}

void PampcModel::velocity_bounds(const StateVec& x_k, Eigen::Vector3d& dv_lower,
                                 Eigen::Vector3d& dv_upper) const {
  dv_lower = Eigen::Vector3d::Constant(-params_.v_max_mps) - x_k.tail<3>();
  dv_upper = Eigen::Vector3d::Constant(params_.v_max_mps) - x_k.tail<3>();
}

}  // namespace swiftlet::control::pampc
