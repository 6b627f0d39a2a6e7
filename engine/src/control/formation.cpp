#include "formsim/control/formation.hpp"

#include "formsim/scene/slots.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <unordered_map>

namespace formsim {

namespace {

// Desired separation and bearing of follower slot `f` from leader slot `i`,
// both in the formation frame: at rest every heading equals the formation's,
// so the follower's offset point sits at slot_f + delta x.
SbcTarget target_between(const Vec2& slot_i, const Vec2& slot_f, double delta) {
  const Vec2 r = slot_f + Vec2(delta, 0) - slot_i;
  return {r.norm(), std::atan2(r.y(), r.x()), 0, 0};
}

}  // namespace

Formation::Formation(const FormationEntry& f)
    : spacing_(f.formation.spacing),
      delta_(f.formation.offset),
      gains_(f.formation.gains),
      max_v_(f.formation.max_speed),
      max_w_(f.formation.max_turn_rate_deg * std::numbers::pi / 180.0) {
  const auto& agents = f.agents;
  std::unordered_map<std::string, int> index;
  for (std::size_t i = 0; i < agents.size(); ++i) index[agents[i].id] = static_cast<int>(i);

  slots_ = formation_slots(agents);
  base_slots_ = slots_;

  laws_.resize(agents.size());
  for (std::size_t k = 0; k < agents.size(); ++k) {
    FollowerLaw& law = laws_[k];
    law.role = agents[k].role;
    if (law.role == Role::Leader) continue;
    law.leader_i = index.at(agents[k].leaders.at(0));
    if (law.role == Role::Ssc) law.leader_j = index.at(agents[k].leaders.at(1));
    law.formation_frame = law.role == Role::Sbc && law.leader_i != 0 &&
                          f.formation.chain_bearing == ChainBearing::Formation;
  }
  for (int i = 0; i < size(); ++i)
    for (int j = i + 1; j < size(); ++j) pairs_.push_back({i, j, 0});
  desired_.resize(static_cast<Eigen::Index>(pairs_.size()));
  set_targets(nullptr, 0);
  xs_.resize(size());
  ys_.resize(size());
  row_.resize(size());
  headings_.resize(agents.size());
}

void Formation::set_targets(const std::vector<Vec2>* target, double rate) {
  // d/dt of the separation from slot i to slot k as beta moves at `rate`.
  auto separation_rate = [&](std::size_t i, std::size_t k) {
    if (!target || rate == 0) return 0.0;
    const Vec2 r = slots_[k] + Vec2(delta_, 0) - slots_[i];
    const Vec2 dr = ((*target)[k] - (*target)[i] - (base_slots_[k] - base_slots_[i])) * rate;
    return r.norm() > 0 ? r.dot(dr) / r.norm() : 0.0;
  };
  moving_ = false;
  for (std::size_t k = 0; k < laws_.size(); ++k) {
    FollowerLaw& law = laws_[k];
    if (law.role == Role::Leader) continue;
    law.target_i = target_between(slots_[law.leader_i], slots_[k], delta_);
    law.target_i.l_d_dot = separation_rate(static_cast<std::size_t>(law.leader_i), k);
    moving_ = moving_ || law.target_i.l_d_dot != 0;
    if (law.role == Role::Ssc) {
      law.target_j = target_between(slots_[law.leader_j], slots_[k], delta_);
      law.target_j.l_d_dot = separation_rate(static_cast<std::size_t>(law.leader_j), k);
      moving_ = moving_ || law.target_j.l_d_dot != 0;
    }
  }
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    pairs_[k].desired = (slots_[pairs_[k].i] - slots_[pairs_[k].j]).norm();
    desired_[static_cast<Eigen::Index>(k)] = pairs_[k].desired;
  }
}

void Formation::set_reshape(const std::vector<Vec2>& target, double beta, double rate) {
  if (beta == beta_ && rate == 0 && !moving_) return;
  beta_ = beta;
  for (std::size_t k = 0; k < slots_.size(); ++k)
    slots_[k] = (1 - beta) * base_slots_[k] + beta * target[k];
  set_targets(&target, rate);
}

void Formation::error(const std::vector<UnicycleState>& states, double& max_err,
                      double& sum_sq) const {
  max_err = 0;
  sum_sq = 0;
  const Eigen::Index n = size();
  for (Eigen::Index k = 0; k < n; ++k) {
    xs_[k] = states[static_cast<std::size_t>(k)].p.x();
    ys_[k] = states[static_cast<std::size_t>(k)].p.y();
  }
  // Row i holds the pairs (i, j > i), contiguous in desired_.
  Eigen::Index first = 0;
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    const Eigen::Index m = n - 1 - i;
    auto e = row_.head(m);
    e = ((xs_.segment(i + 1, m) - xs_[i]).square() + (ys_.segment(i + 1, m) - ys_[i]).square())
            .sqrt();
    e = (e - desired_.segment(first, m)).abs() / spacing_;
    max_err = std::max(max_err, e.maxCoeff());
    sum_sq += e.square().sum();
    first += m;
  }
}

int Formation::command_followers(std::vector<UnicycleState>& states,
                                 std::vector<char>& saturated) const {
  int guarded = 0;
  // Every heading vector once: a leader's is read by each of its followers.
  for (int k = 0; k < size(); ++k) headings_[k] = heading(states[k].theta);
  for (int k = 1; k < size(); ++k) {
    const FollowerLaw& law = laws_[k];
    const int i = law.leader_i, j = law.leader_j;
    Command u;
    if (law.formation_frame) {
      u = sbc_command_in_frame(states[i], headings_[i], states[k], headings_[k], headings_[0],
                               states[0].w, law.target_i, delta_, gains_);
    } else if (law.role == Role::Sbc) {
      u = sbc_command(states[i], headings_[i], states[k], headings_[k], law.target_i, delta_,
                      gains_);
    } else {
      const SscResult r = ssc_command(states[i], headings_[i], states[j], headings_[j], states[k],
                                      headings_[k], law.target_i.l_d, law.target_j.l_d,
                                      law.target_i, law.target_j, delta_, gains_);
      u = r.command;
      guarded += r.guarded ? 1 : 0;
    }
    saturated[k] = saturate(u, max_v_, max_w_) ? 1 : 0;
    states[k].v = u.v;
    states[k].w = u.w;
  }
  return guarded;
}

}  // namespace formsim
