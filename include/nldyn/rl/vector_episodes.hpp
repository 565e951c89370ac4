// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The episode bookkeeping of a vectorised environment, shared by the environments of
/// nldyn/rl: step counts, rewards, terminated and truncated flags, the time limit
/// (gymnasium's TimeLimit: truncated once an episode has taken max_episode_steps steps) and
/// the autoreset (AutoresetMode).

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "nldyn/core/errors.hpp"
#include "nldyn/rl/autoreset_mode.hpp"
#include "nldyn/rl/lane_blocks.hpp"

namespace nldyn::rl {

/// The episodes of N sub-environments.
class VectorEpisodes {
 public:
  /// The default `prefetch` of end_step: nothing.
  struct NoPrefetch {
    void operator()(int /*i*/) const {}
  };

  /// Throws std::invalid_argument unless N >= 1 and max_episode_steps >= 1.
  VectorEpisodes(int environments, AutoresetMode mode, int max_episode_steps)
      : mode_(mode),
        max_steps_(max_episode_steps),
        elapsed_(size(environments), 0),
        active_(size(environments), 1),
        rewards_(size(environments), 0.0),
        terminated_(size(environments), 0),
        truncated_(size(environments), 0),
        due_flags_(size(environments), 0),
        due_(size(environments), 0) {
    nldyn::detail::require(max_episode_steps >= 1, "nldyn::rl: max_episode_steps",
                           static_cast<double>(max_episode_steps), ">= 1");
  }

  int size() const { return static_cast<int>(elapsed_.size()); }

  /// Every episode starts afresh (after the environment has reset every sub-environment).
  void restart() {
    for (std::size_t i = 0; i < elapsed_.size(); ++i) {
      elapsed_[i] = 0;
      active_[i] = 1;
      rewards_[i] = 0;
      terminated_[i] = 0;
      truncated_[i] = 0;
    }
  }

  /// Nonzero for the sub-environments the next step advances: all but those whose episode
  /// ended on the last step in the next-step mode (that step resets them instead). end_step
  /// resets the others after the physics, which overwrites their states and statuses: an
  /// environment may therefore step every sub-environment, masked or not, with the same
  /// result (the unmasked batch step costs less).
  const std::vector<unsigned char>& active() const { return active_; }

  /// After the physics: for every sub-environment that was stepped (`active()`), records
  /// `reward[i]`, `terminal[i]` (nonzero: the episode ended in a terminal state) and the time
  /// limit; resets `reset(i)` the ones whose reset is due, in increasing i (those that were
  /// not stepped in the next-step mode, with reward 0 and no flags; those whose episode ends
  /// now in the same-step mode, after `save_final(i)`). The flags are computed in blocks
  /// (lane_blocks.hpp) that compilers vectorise; the resets follow in one loop.
  template <class Reset, class SaveFinal, class Prefetch = NoPrefetch>
  void end_step(const std::vector<unsigned char>& terminal, const std::vector<double>& reward,
                Reset&& reset, SaveFinal&& save_final, Prefetch&& prefetch = Prefetch{}) {
    end_blocks(
        terminal,
        [&](std::size_t first, auto count) {
          reward_block(count, active_.data() + first, reward.data() + first,
                       rewards_.data() + first);
        },
        reset, save_final, prefetch);
  }

  /// end_step with the same reward for every sub-environment stepped.
  template <class Reset, class SaveFinal, class Prefetch = NoPrefetch>
  void end_step(const std::vector<unsigned char>& terminal, double reward, Reset&& reset,
                SaveFinal&& save_final, Prefetch&& prefetch = Prefetch{}) {
    end_blocks(
        terminal,
        [&](std::size_t first, auto count) {
          constant_reward_block(count, reward, active_.data() + first, rewards_.data() + first);
        },
        reset, save_final, prefetch);
  }

  /// The reward of the last step, per sub-environment.
  const std::vector<double>& rewards() const { return rewards_; }
  /// Nonzero where the last step ended the episode by the dynamics (a terminal state).
  const std::vector<unsigned char>& terminated() const { return terminated_; }
  /// Nonzero where the last step ended the episode by the time limit.
  const std::vector<unsigned char>& truncated() const { return truncated_; }
  /// The steps taken in the current episode.
  const std::vector<int>& elapsed_steps() const { return elapsed_; }
  AutoresetMode mode() const { return mode_; }
  int max_episode_steps() const { return max_steps_; }

 private:
  static std::size_t size(int environments) {
    nldyn::detail::require(environments >= 1, "nldyn::rl: the number of environments",
                           static_cast<double>(environments), ">= 1");
    return static_cast<std::size_t>(environments);
  }

  // end_step, the rewards of a block from rewards(first, count).
  template <class Rewards, class Reset, class SaveFinal, class Prefetch>
  void end_blocks(const std::vector<unsigned char>& terminal, Rewards&& rewards, Reset& reset,
                  SaveFinal& save_final, Prefetch& prefetch) {
    const bool same_step = mode_ == AutoresetMode::same_step;
    // Every block's flags first, then the due flags read back as words (not right after the
    // byte stores, which would stall their forwarding).
    detail::for_each_block(elapsed_.size(), [&](std::size_t first, auto count) {
      rewards(first, count);
      if (same_step) {
        flag_block<true>(count, max_steps_, terminal.data() + first, active_.data() + first,
                         elapsed_.data() + first, terminated_.data() + first,
                         truncated_.data() + first, due_flags_.data() + first);
      } else {
        flag_block<false>(count, max_steps_, terminal.data() + first, active_.data() + first,
                          elapsed_.data() + first, terminated_.data() + first,
                          truncated_.data() + first, due_flags_.data() + first);
      }
    });
    std::size_t resets = 0;
    detail::for_each_block(elapsed_.size(), [&](std::size_t first, auto count) {
      detail::for_each_set_bit(
          detail::flag_bits(count, due_flags_.data() + first),
          [&](std::size_t j) { due_[resets++] = static_cast<int>(first + j); });
    });
    // The resets after every block's flags, in one loop without data-dependent branches, so
    // that consecutive resets overlap (their generators' states are mostly out of cache).
    for (std::size_t r = 0; r < resets; ++r) {
      if (r + detail::prefetch_distance < resets) prefetch(due_[r + detail::prefetch_distance]);
      const int i = due_[r];
      if (same_step) save_final(i);
      reset(i);
    }
  }

  // The rewards of the lanes [0, count) of a block: `reward` where the lane was stepped, +0
  // elsewhere.
  template <class Count>
  static NLDYN_ALWAYS_INLINE void constant_reward_block(Count count, double reward,
                                                        const unsigned char* NLDYN_RESTRICT active,
                                                        double* NLDYN_RESTRICT rewards) {
    for (std::size_t j = 0; j < count; ++j) rewards[j] = active[j] != 0 ? reward : 0.0;
  }

  // The rewards of the lanes [0, count) of one block: reward[j] where the lane was stepped,
  // +0 elsewhere (the bits masked: g++ -O2 vectorises this form, not a select).
  template <class Count>
  static NLDYN_ALWAYS_INLINE void reward_block(Count count,
                                               const unsigned char* NLDYN_RESTRICT active,
                                               const double* NLDYN_RESTRICT reward,
                                               double* NLDYN_RESTRICT rewards) {
    for (std::size_t j = 0; j < count; ++j) {
      std::uint64_t bits;
      std::memcpy(&bits, reward + j, sizeof bits);
      bits &= std::uint64_t{0} - (active[j] != 0 ? 1u : 0u);
      std::memcpy(rewards + j, &bits, sizeof bits);
    }
  }

  // The flags of the lanes [0, count) of one block, without a branch, in 0/1 bytes (g++
  // vectorises the loop in this form); due[j] is set where the reset is due: the next-step
  // mode resets the lanes not stepped, the same-step mode the ones that finish now (their
  // step count restarts at 0). `active` becomes the lanes the next step advances.
  template <bool SameStep, class Count>
  static NLDYN_ALWAYS_INLINE void flag_block(Count count, int max_steps,
                                             const unsigned char* NLDYN_RESTRICT terminal,
                                             unsigned char* NLDYN_RESTRICT active,
                                             int* NLDYN_RESTRICT elapsed,
                                             unsigned char* NLDYN_RESTRICT terminated,
                                             unsigned char* NLDYN_RESTRICT truncated,
                                             unsigned char* NLDYN_RESTRICT due) {
    for (std::size_t j = 0; j < count; ++j) {
      const unsigned char stepped = active[j] != 0 ? 1 : 0;
      const int steps = (elapsed[j] + 1) * stepped;
      const unsigned char ended = stepped & (terminal[j] != 0 ? 1 : 0);
      const unsigned char limited = stepped & (steps >= max_steps ? 1 : 0);
      const unsigned char done = ended | limited;
      terminated[j] = ended;
      truncated[j] = limited;
      if constexpr (SameStep) {
        elapsed[j] = done != 0 ? 0 : steps;
        due[j] = done;
      } else {
        elapsed[j] = steps;
        active[j] = done ^ 1;
        due[j] = stepped ^ 1;
      }
    }
  }

  AutoresetMode mode_;
  int max_steps_;
  std::vector<int> elapsed_;
  std::vector<unsigned char> active_;
  std::vector<double> rewards_;
  std::vector<unsigned char> terminated_;
  std::vector<unsigned char> truncated_;
  std::vector<unsigned char> due_flags_;  // scratch: nonzero where end_step resets
  std::vector<int> due_;                  // scratch: the sub-environments end_step resets
};

}  // namespace nldyn::rl
