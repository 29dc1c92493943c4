#include <decobench/robot/kinematics.h>

#include <Eigen/Cholesky>
#include <random>

namespace decobench::robot {

const char* IkStatusName(IkStatus status) {
  switch (status) {
    case IkStatus::kSolved: return "solved";
    case IkStatus::kOutOfReach: return "out_of_reach";
    case IkStatus::kNotConverged: return "not_converged";
    case IkStatus::kRejected: return "rejected";
  }
  return "unknown";
}

Kinematics::Kinematics() : Kinematics(sim::Model::FromFile(PandaModelPath())) {}

Kinematics::Kinematics(sim::ModelPtr robot_model) : model_(std::move(robot_model)) {
  data_ = mj_makeData(model_->get());
  handles_ = PandaHandles::Resolve(*model_);
  jacp_.resize(3 * model_->get()->nv);
  jacr_.resize(3 * model_->get()->nv);
  SetQ(PandaLimits::Home());
  shoulder_ = ForwardBody(PandaLimits::Home(), "panda_link2").position;
}

Kinematics::~Kinematics() { mj_deleteData(data_); }

void Kinematics::SetQ(const ArmConfig& q) {
  handles_.SetArmQpos(data_, q);
  mj_kinematics(model_->get(), data_);
}

Pose Kinematics::ForwardTcp(const ArmConfig& q) {
  SetQ(q);
  return handles_.TcpPose(data_);
}

Pose Kinematics::ForwardBody(const ArmConfig& q, const std::string& body) {
  SetQ(q);
  int id = model_->BodyId(body);
  return Pose::FromMujoco(data_->xpos + 3 * id, data_->xquat + 4 * id);
}

Eigen::Matrix<double, 6, kArmDof> Kinematics::Jacobian(const ArmConfig& q) {
  SetQ(q);
  mj_comPos(model_->get(), data_);
  mj_jacSite(model_->get(), data_, jacp_.data(), jacr_.data(), handles_.tcp_site);
  const int nv = model_->get()->nv;
  Eigen::Matrix<double, 6, kArmDof> j;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < kArmDof; ++c) {
      j(r, c) = jacp_[r * nv + handles_.arm_dof[c]];
      j(r + 3, c) = jacr_[r * nv + handles_.arm_dof[c]];
    }
  }
  return j;
}

bool Kinematics::Iterate(const Pose& target, ArmConfig& q, const IkOptions& o, double& pos_err,
                         double& rot_err, int& iterations) {
  const ArmConfig lower = PandaLimits::Lower(), upper = PandaLimits::Upper();
  const ArmConfig home = PandaLimits::Home();
  // Phase 1 solves the task alone; phase 2 (after the first convergence) adds the null-space
  // pull toward home and keeps the last on-target configuration, so the pull can never cost a
  // solution.
  bool refining = false;
  ArmConfig last_on_target = q;
  double last_pos_err = 0, last_rot_err = 0;
  for (int it = 0; it < o.max_iterations; ++it) {
    ++iterations;
    Eigen::Matrix<double, 6, kArmDof> j = Jacobian(q);  // also updates the TCP pose
    Pose current = handles_.TcpPose(data_);
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = target.position - current.position;
    Eigen::AngleAxisd aa(target.orientation * current.orientation.conjugate());
    double angle = aa.angle();
    if (angle > M_PI) angle -= 2 * M_PI;
    e.tail<3>() = angle * aa.axis();
    pos_err = e.head<3>().norm();
    rot_err = std::abs(angle);
    const bool converged = pos_err < o.position_tolerance && rot_err < o.rotation_tolerance;
    if (converged) {
      if (o.null_space_gain <= 0.0) return true;
      refining = true;
      last_on_target = q;
      last_pos_err = pos_err;
      last_rot_err = rot_err;
    }

    // Damped least squares: dq = J^T (J J^T + lambda^2 I)^-1 e.
    Eigen::Matrix<double, 6, 6> jjt = j * j.transpose();
    jjt.diagonal().array() += o.damping * o.damping;
    ArmConfig dq = j.transpose() * Eigen::LDLT<Eigen::Matrix<double, 6, 6>>(jjt).solve(e);
    if (refining) {
      // The projector uses an (almost) undamped pseudo-inverse so the pull stays out of the task.
      Eigen::Matrix<double, 6, 6> jjt0 = j * j.transpose();
      jjt0.diagonal().array() += 1e-8;
      Eigen::Matrix<double, kArmDof, kArmDof> null =
          Eigen::Matrix<double, kArmDof, kArmDof>::Identity() -
          j.transpose() * Eigen::LDLT<Eigen::Matrix<double, 6, 6>>(jjt0).solve(j);
      const ArmConfig null_step = null * (o.null_space_gain * (home - q));
      if (converged && null_step.cwiseAbs().maxCoeff() < o.null_space_tolerance) return true;
      dq += null_step;
    }
    double biggest = dq.cwiseAbs().maxCoeff();
    if (biggest > o.max_step) dq *= o.max_step / biggest;
    q = (q + dq).cwiseMax(lower).cwiseMin(upper);
  }
  if (refining) {
    q = last_on_target;
    pos_err = last_pos_err;
    rot_err = last_rot_err;
    return true;
  }
  return false;
}

IkResult Kinematics::Solve(const Pose& target, const ArmConfig& seed, const IkOptions& o,
                           const std::function<bool(const ArmConfig&)>& accept) {
  IkResult result;
  if ((target.position - shoulder_).norm() > kMaxReach) {
    result.status = IkStatus::kOutOfReach;
    result.q = seed;
    result.position_error = (target.position - shoulder_).norm() - kMaxReach;
    return result;
  }
  std::mt19937 rng(o.seed);
  const ArmConfig lower = PandaLimits::Lower(), upper = PandaLimits::Upper();
  double best_score = std::numeric_limits<double>::infinity();
  bool any_solution = false;
  for (int attempt = 0; attempt < o.max_attempts; ++attempt) {
    ArmConfig q;
    if (attempt == 0) {
      q = seed.cwiseMax(lower).cwiseMin(upper);
    } else if (attempt == 1) {
      q = PandaLimits::Home();
    } else {
      std::uniform_real_distribution<double> u(0.0, 1.0);
      for (int i = 0; i < kArmDof; ++i) q[i] = lower[i] + u(rng) * (upper[i] - lower[i]);
    }
    double pos_err = 0, rot_err = 0;
    ++result.attempts;
    bool converged = Iterate(target, q, o, pos_err, rot_err, result.iterations);
    if (converged) {
      any_solution = true;
      if (!accept || accept(q)) {
        result.status = IkStatus::kSolved;
        result.q = q;
        result.position_error = pos_err;
        result.rotation_error = rot_err;
        return result;
      }
    }
    double score = pos_err + 0.1 * rot_err;
    if (score < best_score) {
      best_score = score;
      result.q = q;
      result.position_error = pos_err;
      result.rotation_error = rot_err;
    }
  }
  result.status = any_solution ? IkStatus::kRejected : IkStatus::kNotConverged;
  return result;
}

}  // namespace decobench::robot
