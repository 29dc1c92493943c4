#include <decobench/sim/simulation.h>

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace decobench::sim {
namespace {

template <typename T>
void CopyOut(std::vector<mjtNum>& out, const T* src, int n) {
  out.assign(src, src + n);
}

void CopyIn(mjtNum* dst, const std::vector<mjtNum>& in, int n, const char* field) {
  if (static_cast<int>(in.size()) != n) {
    throw std::invalid_argument(
        fmt::format("state field '{}' has {} values, the model needs {}", field, in.size(), n));
  }
  std::copy(in.begin(), in.end(), dst);
}

}  // namespace

Simulation::Simulation(ModelPtr model) : model_(std::move(model)) {
  InstallMujocoErrorHandlers();
  data_ = mj_makeData(model_->get());
  if (!data_) throw MujocoError(model_->source() + ": mj_makeData failed");
  mj_forward(m(), data_);
}

Simulation::~Simulation() { mj_deleteData(data_); }

void Simulation::Reset(int key) {
  if (key >= 0) {
    mj_resetDataKeyframe(m(), data_, key);
  } else {
    mj_resetData(m(), data_);
  }
  mj_forward(m(), data_);
}

void Simulation::Step(const std::function<void(Simulation&)>& before_step2) {
  if (before_step2) {
    mj_step1(m(), data_);
    before_step2(*this);
    mj_step2(m(), data_);
  } else {
    mj_step(m(), data_);
  }
}

void Simulation::Forward() { mj_forward(m(), data_); }

void Simulation::CheckWarnings() const {
  for (int i = 0; i < mjNWARNING; ++i) {
    if (data_->warning[i].number > 0) {
      static constexpr const char* kNames[mjNWARNING] = {
          "inertia matrix too close to singular", "contact buffer full", "constraint buffer full",
          "visual geom buffer full",  "bad qpos (NaN/inf or huge)", "bad qvel (NaN/inf or huge)",
          "bad qacc (NaN/inf or huge)", "bad ctrl (NaN/inf or huge)"};
      std::string detail = TakeLastMujocoWarning();
      throw MujocoError(fmt::format("{}: MuJoCo warning at t={:.4f}s: {} (info {}){}{}",
                                    model_->source(), data_->time, kNames[i],
                                    data_->warning[i].lastinfo, detail.empty() ? "" : ": ", detail));
    }
  }
}

State Simulation::SaveState() const {
  const mjModel* mm = m();
  State s;
  s.time = data_->time;
  CopyOut(s.qpos, data_->qpos, mm->nq);
  CopyOut(s.qvel, data_->qvel, mm->nv);
  CopyOut(s.act, data_->act, mm->na);
  CopyOut(s.ctrl, data_->ctrl, mm->nu);
  CopyOut(s.qacc_warmstart, data_->qacc_warmstart, mm->nv);
  CopyOut(s.qfrc_applied, data_->qfrc_applied, mm->nv);
  CopyOut(s.xfrc_applied, data_->xfrc_applied, 6 * mm->nbody);
  CopyOut(s.mocap_pos, data_->mocap_pos, 3 * mm->nmocap);
  CopyOut(s.mocap_quat, data_->mocap_quat, 4 * mm->nmocap);
  return s;
}

void Simulation::RestoreState(const State& s) {
  const mjModel* mm = m();
  CopyIn(data_->qpos, s.qpos, mm->nq, "qpos");
  CopyIn(data_->qvel, s.qvel, mm->nv, "qvel");
  CopyIn(data_->act, s.act, mm->na, "act");
  CopyIn(data_->ctrl, s.ctrl, mm->nu, "ctrl");
  CopyIn(data_->qacc_warmstart, s.qacc_warmstart, mm->nv, "qacc_warmstart");
  CopyIn(data_->qfrc_applied, s.qfrc_applied, mm->nv, "qfrc_applied");
  CopyIn(data_->xfrc_applied, s.xfrc_applied, 6 * mm->nbody, "xfrc_applied");
  CopyIn(data_->mocap_pos, s.mocap_pos, 3 * mm->nmocap, "mocap_pos");
  CopyIn(data_->mocap_quat, s.mocap_quat, 4 * mm->nmocap, "mocap_quat");
  data_->time = s.time;
  mj_forward(mm, data_);
  // mj_forward overwrites the solver warm start; put the saved one back so the next step is
  // bit-identical to the step the original run took.
  CopyIn(data_->qacc_warmstart, s.qacc_warmstart, mm->nv, "qacc_warmstart");
}

std::vector<double> State::Flatten() const {
  std::vector<double> flat{time};
  for (const auto* v : {&qpos, &qvel, &act, &ctrl, &qacc_warmstart, &qfrc_applied, &xfrc_applied,
                        &mocap_pos, &mocap_quat}) {
    flat.insert(flat.end(), v->begin(), v->end());
  }
  return flat;
}

State State::Unflatten(const mjModel* m, const std::vector<double>& flat) {
  const int sizes[] = {m->nq, m->nv, m->na, m->nu, m->nv, m->nv, 6 * m->nbody, 3 * m->nmocap,
                       4 * m->nmocap};
  size_t expected = 1;
  for (int n : sizes) expected += n;
  if (flat.size() != expected) {
    throw std::invalid_argument(fmt::format(
        "flattened state has {} values, the model needs {}", flat.size(), expected));
  }
  State s;
  s.time = flat[0];
  size_t at = 1;
  int i = 0;
  for (auto* v : {&s.qpos, &s.qvel, &s.act, &s.ctrl, &s.qacc_warmstart, &s.qfrc_applied,
                  &s.xfrc_applied, &s.mocap_pos, &s.mocap_quat}) {
    v->assign(flat.begin() + at, flat.begin() + at + sizes[i]);
    at += sizes[i++];
  }
  return s;
}

}  // namespace decobench::sim
